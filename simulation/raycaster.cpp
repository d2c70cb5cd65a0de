#include "simulation/raycaster.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

namespace kitchenmap::sim {
namespace {
using Kernel = CGAL::Simple_cartesian<double>;
using Triangle = Kernel::Triangle_3;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, std::vector<Triangle>::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
}  // namespace

struct Raycaster::Impl {
  explicit Impl(const TriangleMesh& mesh) {
    auto point = [&](int i) { const Eigen::Vector3d& v = mesh.vertices[std::size_t(i)]; return Kernel::Point_3(v.x(), v.y(), v.z()); };
    triangles.reserve(mesh.size());
    for (const Eigen::Vector3i& f : mesh.faces) triangles.emplace_back(point(f[0]), point(f[1]), point(f[2]));
    tree.insert(triangles.begin(), triangles.end());
    tree.build();
    tree.accelerate_distance_queries();
  }
  std::vector<Triangle> triangles;
  Tree tree;
};

Raycaster::Raycaster(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>(mesh)) {}
Raycaster::~Raycaster() = default;

std::optional<Hit> Raycaster::cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double max_range) const {
  const Kernel::Ray_3 ray(Kernel::Point_3(origin.x(), origin.y(), origin.z()),
                          Kernel::Vector_3(direction.x(), direction.y(), direction.z()));
  const auto hit = impl_->tree.first_intersection(ray);
  if (!hit) return std::nullopt;
  const Kernel::Point_3* p = boost::get<Kernel::Point_3>(&hit->first);
  if (!p) return std::nullopt;  // the ray runs inside a triangle's plane: no surface seen
  const Eigen::Vector3d at(p->x(), p->y(), p->z());
  Hit h;
  h.range = (at - origin).norm();
  if (h.range > max_range) return std::nullopt;
  h.face = std::size_t(hit->second - impl_->triangles.begin());
  const Triangle& t = *hit->second;
  const Kernel::Vector_3 n = CGAL::cross_product(t[1] - t[0], t[2] - t[0]);
  h.normal = Eigen::Vector3d(n.x(), n.y(), n.z()).normalized();
  return h;
}

}  // namespace kitchenmap::sim
