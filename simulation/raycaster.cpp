#include "simulation/raycaster.h"

#include "simulation/detail/cgal_triangles.h"

namespace kitchenmap::sim {
using namespace detail;

struct Raycaster::Impl {
  explicit Impl(const TriangleMesh& mesh) {
    triangles.reserve(mesh.size());
    for (const Eigen::Vector3i& f : mesh.faces) triangles.push_back(cgalTriangle(mesh, f));
    buildTree(triangles, tree);
  }
  std::vector<Triangle> triangles;
  Tree tree;
};

Raycaster::Raycaster(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>(mesh)) {}
Raycaster::~Raycaster() = default;

std::optional<Hit> Raycaster::cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double max_range) const {
  const Kernel::Ray_3 ray(cgalPoint(origin), Kernel::Vector_3(direction.x(), direction.y(), direction.z()));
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
