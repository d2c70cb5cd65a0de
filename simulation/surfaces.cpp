#include "simulation/surfaces.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/knn.h"
#include "core/statistics.h"
#include "simulation/detail/draws.h"

namespace kitchenmap {
namespace {

class PlanePatch : public AnalyticSurface {
 public:
  explicit PlanePatch(double side) : half_(side / 2) {}
  std::string name() const override { return "plane"; }
  double area() const override { return 4 * half_ * half_; }
  void sample(Random& r, Eigen::Vector3d& p, Eigen::Vector3d& n) const override {
    p = {(2 * r.uniform() - 1) * half_, (2 * r.uniform() - 1) * half_, 0};
    n = Eigen::Vector3d::UnitZ();
  }
  double distance(const Eigen::Vector3d& p) const override {
    const double dx = std::max(0.0, std::abs(p.x()) - half_), dy = std::max(0.0, std::abs(p.y()) - half_);
    return std::sqrt(dx * dx + dy * dy + p.z() * p.z());
  }

 private:
  double half_;
};

class Sphere : public AnalyticSurface {
 public:
  explicit Sphere(double radius) : r_(radius) {}
  std::string name() const override { return "sphere"; }
  double area() const override { return 4 * M_PI * r_ * r_; }
  void sample(Random& r, Eigen::Vector3d& p, Eigen::Vector3d& n) const override {
    const double z = 2 * r.uniform() - 1, phi = 2 * M_PI * r.uniform(), s = std::sqrt(1 - z * z);
    n = {s * std::cos(phi), s * std::sin(phi), z};
    p = r_ * n;
  }
  double distance(const Eigen::Vector3d& p) const override { return std::abs(p.norm() - r_); }

 private:
  double r_;
};

class Cylinder : public AnalyticSurface {
 public:
  Cylinder(double radius, double height) : r_(radius), h_(height) {}
  std::string name() const override { return "cylinder"; }
  double area() const override { return 2 * M_PI * r_ * h_; }
  void sample(Random& r, Eigen::Vector3d& p, Eigen::Vector3d& n) const override {
    const double phi = 2 * M_PI * r.uniform();
    n = {std::cos(phi), std::sin(phi), 0};
    p = {r_ * n.x(), r_ * n.y(), h_ * r.uniform()};
  }
  double distance(const Eigen::Vector3d& p) const override {
    const double radial = std::hypot(p.x(), p.y()) - r_;
    const double dz = p.z() < 0 ? -p.z() : (p.z() > h_ ? p.z() - h_ : 0.0);
    return std::sqrt(radial * radial + dz * dz);
  }

 private:
  double r_, h_;
};

Point toPoint(const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  Point q;
  q.getVector3fMap() = p.cast<float>();
  q.getNormalVector3fMap() = n.cast<float>();
  return q;
}

}  // namespace

std::unique_ptr<AnalyticSurface> makePlanePatch(double side) { return std::make_unique<PlanePatch>(side); }
std::unique_ptr<AnalyticSurface> makeSphere(double radius) { return std::make_unique<Sphere>(radius); }
std::unique_ptr<AnalyticSurface> makeCylinder(double radius, double height) { return std::make_unique<Cylinder>(radius, height); }

SampledSurface sampleSurface(const AnalyticSurface& surface, const SurfaceSampling& s) {
  SampledSurface out;
  Random r(s.seed, 0);
  Eigen::Vector3d p, n;
  for (int h = 0; h < s.holes; ++h) {
    surface.sample(r, p, n);
    out.hole_centres.push_back(p);
  }
  const std::size_t count = static_cast<std::size_t>(surface.area() / (s.spacing * s.spacing));
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (std::size_t i = 0; i < count; ++i) {
    surface.sample(r, p, n);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    const bool in_hole = std::any_of(out.hole_centres.begin(), out.hole_centres.end(),
                                     [&](const Eigen::Vector3d& c) { return (p - c).norm() < s.hole_diameter / 2; });
    if (!in_hole) out.cloud.push_back(toPoint(p + s.noise_stddev * r.gaussian() * n, n));
  }
  out.surface_points = out.cloud.size();
  const std::size_t sparse = static_cast<std::size_t>(s.sparse_outliers * double(out.surface_points));
  const Eigen::Vector3d margin = Eigen::Vector3d::Constant(0.05);
  for (std::size_t i = 0; i < sparse; ++i) {
    const Eigen::Vector3d u = detail::uniformVector(r);
    out.cloud.push_back(toPoint(lo - margin + u.cwiseProduct(hi - lo + 2 * margin), Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN())));
  }
  // Clusters of about 20 points, each a few millimetres off the surface along its normal.
  const std::size_t clustered = static_cast<std::size_t>(s.clustered_outliers * double(out.surface_points));
  for (std::size_t done = 0; done < clustered;) {
    surface.sample(r, p, n);
    const Eigen::Vector3d centre = p + s.cluster_offset * (r.uniform() < 0.5 ? -1.0 : 1.0) * n;
    for (int j = 0; j < 20 && done < clustered; ++j, ++done)
      out.cloud.push_back(toPoint(centre + s.cluster_radius * detail::gaussianVector(r) / 2, n));
  }
  out.cloud.width = static_cast<std::uint32_t>(out.cloud.size());
  out.cloud.height = 1;
  return out;
}

std::vector<Eigen::Vector3d> referencePoints(const AnalyticSurface& surface, double spacing, unsigned seed) {
  Random r(seed, 1);
  std::vector<Eigen::Vector3d> out;
  Eigen::Vector3d p, n;
  const std::size_t count = static_cast<std::size_t>(surface.area() / (spacing * spacing));
  for (std::size_t i = 0; i < count; ++i) {
    surface.sample(r, p, n);
    out.push_back(p);
  }
  return out;
}

SurfaceError measureAgainst(const AnalyticSurface& surface, const Cloud& points, const std::vector<Eigen::Vector3d>& reference,
                            double coverage_distance) {
  SurfaceError e;
  if (points.empty()) return e;
  std::vector<double> d;
  for (const Point& p : points) d.push_back(surface.distance(p.getVector3fMap().cast<double>()));
  double sum_sq = 0;
  for (double x : d) sum_sq += x * x;
  e.rms = std::sqrt(sum_sq / double(d.size()));
  e.p95 = quantile(d, 0.95);
  const KnnIndex index(points);
  std::size_t covered = 0;
  for (const Eigen::Vector3d& r : reference) {
    std::uint32_t idx;
    float sq;
    if (index.nearest(r.cast<float>(), 1, &idx, &sq) == 1 && std::sqrt(sq) <= coverage_distance) ++covered;
  }
  e.coverage = reference.empty() ? 0 : double(covered) / double(reference.size());
  return e;
}

}  // namespace kitchenmap
