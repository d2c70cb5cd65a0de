#include "simulation/kitchenware.h"

#include <cmath>

#include "core/errors.h"
#include "simulation/detail/draws.h"

namespace kitchenmap::sim {
namespace {

using kitchenmap::detail::between;

// An open vessel: outside from the foot up to the rim, inside back down to the floor. `outer(s)`
// gives the outer radius at height share s in [0, 1].
template <typename Radius>
std::vector<Eigen::Vector2d> vesselProfile(Radius outer, double height, double wall, double floor, int steps = 12) {
  std::vector<Eigen::Vector2d> p = {{0, 0}};
  for (int k = 0; k <= steps; ++k) p.push_back({outer(double(k) / steps), height * k / steps});
  for (int k = steps; k >= 0; --k) {
    const double z = floor + (height - floor) * k / steps;
    p.push_back({std::max(0.0, outer(z / height) - wall), z});
  }
  p.push_back({0, floor});
  return p;
}

TriangleMesh box(Random& r) {
  // Cereal boxes, tea boxes, flat packs, cubes: sides 3-35 cm.
  const double sz = between(r, 0.04, 0.35), sy = between(r, 0.03, 0.15), sx = between(r, 0.05, 0.3);
  TriangleMesh m = makeBox({sx, sy, sz});
  for (Eigen::Vector3d& v : m.vertices) v.z() += sz / 2;
  return m;
}

TriangleMesh can(Random& r) {
  // Tuna tins to tall drink cans, with a rolled rim.
  const double h = between(r, 0.04, 0.2), radius = between(r, 0.025, 0.055), rim = 0.004;
  const std::vector<Eigen::Vector2d> profile = {{0, 0}, {radius - rim, 0}, {radius, rim}, {radius, h - rim},
                                                {radius - rim, h}, {0, h}};
  return lathe(profile);
}

TriangleMesh bottle(Random& r) {
  const double radius = between(r, 0.025, 0.05), body = between(r, 0.1, 0.24), shoulder = between(r, 0.02, 0.06);
  const double neck_r = between(r, 0.01, 0.02), neck = between(r, 0.02, 0.08);
  std::vector<Eigen::Vector2d> p = {{0, 0}, {radius, 0}, {radius, body}};
  for (int k = 1; k <= 6; ++k) {  // a rounded shoulder
    const double a = M_PI / 2 * k / 6;
    p.push_back({neck_r + (radius - neck_r) * std::cos(a), body + shoulder * std::sin(a)});
  }
  p.push_back({neck_r, body + shoulder + neck});
  p.push_back({0, body + shoulder + neck});
  TriangleMesh m = lathe(p);
  // Squeeze bottles (mustard, detergent) are flattened: an elliptic body.
  if (r.uniform() < 0.4) {
    const double flat = between(r, 0.45, 0.8);
    for (Eigen::Vector3d& v : m.vertices) v.y() *= flat;
  }
  return m;
}

TriangleMesh bowl(Random& r) {
  const double rim = between(r, 0.06, 0.13), height = between(r, 0.04, 0.1), foot = rim * between(r, 0.35, 0.55);
  const double wall = between(r, 0.003, 0.007), roundness = between(r, 0.3, 1.0);
  const auto outer = [=](double s) { return foot + (rim - foot) * (roundness * std::sin(s * M_PI / 2) + (1 - roundness) * s); };
  return lathe(vesselProfile(outer, height, wall, wall * 1.5));
}

// A handle: a tube bent along a half ring in the x-z plane, from (x0, z0) out and back to (x0, z1).
TriangleMesh handle(double x0, double z0, double z1, double reach, double tube) {
  TriangleMesh m;
  const int steps = 10;
  const double rz = (z1 - z0) / 2, zc = (z0 + z1) / 2;
  for (int k = 0; k < steps; ++k) {
    const double a = -M_PI / 2 + M_PI * (k + 0.5) / steps;
    const Eigen::Vector3d c(x0 + reach * std::cos(a), 0, zc + rz * std::sin(a));
    m.append(makeBox({tube, tube, M_PI * rz / steps + tube}), Eigen::Isometry3d(Eigen::Translation3d(c)), 0);
  }
  return m;
}

TriangleMesh mug(Random& r) {
  const double radius = between(r, 0.03, 0.05), height = between(r, 0.07, 0.12), wall = between(r, 0.003, 0.006);
  const double taper = between(r, 0.0, 0.25) * (r.uniform() < 0.4);  // cups widen towards the rim
  const bool with_handle = r.uniform() < 0.8;
  const auto outer = [=](double s) { return radius * (1 - taper / 2 + taper * s); };
  TriangleMesh m = lathe(vesselProfile(outer, height, wall, wall * 1.5));
  if (with_handle) m.append(handle(radius, height * 0.2, height * 0.8, between(r, 0.02, 0.035), 0.01), Eigen::Isometry3d::Identity(), 0);
  return m;
}

TriangleMesh plate(Random& r) {
  const double kind = r.uniform();
  if (kind < 0.25) {  // square plates
    const double side = between(r, 0.15, 0.28), h = between(r, 0.012, 0.025);
    TriangleMesh m = makeBox({side, side, h});
    for (Eigen::Vector3d& v : m.vertices) v.z() += h / 2;
    return m;
  }
  // Round plates and saucers: a low foot, a flat well and a raised rim.
  const double radius = kind < 0.45 ? between(r, 0.06, 0.085) : between(r, 0.09, 0.15);
  const double h = between(r, 0.012, 0.03), well = radius * between(r, 0.55, 0.75), t = 0.004;
  const std::vector<Eigen::Vector2d> p = {{0, 0}, {well * 0.8, 0}, {well, t}, {radius, h}, {radius - t, h}, {well, 2 * t},
                                          {0, 2 * t}};
  return lathe(p, 40);
}

}  // namespace

const std::vector<std::string>& defaultClasses() {
  static const std::vector<std::string> classes = {"box", "can", "bottle", "bowl", "mug", "plate"};
  return classes;
}

TriangleMesh lathe(const std::vector<Eigen::Vector2d>& profile, int segments) {
  TriangleMesh m;
  const int n = int(profile.size());
  for (int s = 0; s < segments; ++s) {
    const double a = 2 * M_PI * s / segments;
    for (const Eigen::Vector2d& q : profile) m.vertices.push_back({q.x() * std::cos(a), q.x() * std::sin(a), q.y()});
  }
  for (int s = 0; s < segments; ++s) {
    const int t = (s + 1) % segments;
    for (int k = 0; k + 1 < n; ++k) {
      const int a = s * n + k, b = t * n + k, c = t * n + k + 1, d = s * n + k + 1;
      m.faces.push_back({a, b, c});
      m.faces.push_back({a, c, d});
    }
  }
  m.face_part.assign(m.faces.size(), 0);
  return m;
}

TriangleMesh makeKitchenware(const std::string& cls, Random& random) {
  if (cls == "box") return box(random);
  if (cls == "can") return can(random);
  if (cls == "bottle") return bottle(random);
  if (cls == "bowl") return bowl(random);
  if (cls == "mug") return mug(random);
  if (cls == "plate") return plate(random);
  throw InputError(cls, "no procedural meshes for this class (box, can, bottle, bowl, mug, plate)");
}

}  // namespace kitchenmap::sim
