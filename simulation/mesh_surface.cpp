#include "simulation/mesh_surface.h"

#include <algorithm>

#include "simulation/detail/cgal_triangles.h"

namespace kitchenmap::sim {
namespace {
using namespace detail;

class MeshSurface : public AnalyticSurface {
 public:
  MeshSurface(const TriangleMesh& mesh, std::string name) : name_(std::move(name)) {
    double total = 0;
    for (const Eigen::Vector3i& f : mesh.faces) {
      const Face face = faceOf(mesh, f);
      const double area = face.area();
      if (!(area > 0)) continue;  // degenerate faces carry no surface
      corners_.push_back({face.a, face.b, face.c});
      triangles_.push_back(cgalTriangle(mesh, f));
      total += area;
      cumulative_.push_back(total);
    }
    area_ = total;
    buildTree(triangles_, tree_);
  }

  std::string name() const override { return name_; }
  double area() const override { return area_; }

  void sample(Random& r, Eigen::Vector3d& p, Eigen::Vector3d& n) const override {
    const double target = r.uniform() * area_;
    const std::size_t t = std::min(corners_.size() - 1, std::size_t(std::upper_bound(cumulative_.begin(), cumulative_.end(), target) - cumulative_.begin()));
    double u = r.uniform(), v = r.uniform();
    if (u + v > 1) u = 1 - u, v = 1 - v;  // fold into the triangle: uniform over its area
    const auto& c = corners_[t];
    p = c[0] + u * (c[1] - c[0]) + v * (c[2] - c[0]);
    n = (c[1] - c[0]).cross(c[2] - c[0]).normalized();
  }

  double distance(const Eigen::Vector3d& p) const override {
    return std::sqrt(tree_.squared_distance(cgalPoint(p)));
  }

 private:
  std::string name_;
  std::vector<std::array<Eigen::Vector3d, 3>> corners_;
  std::vector<double> cumulative_;
  std::vector<Triangle> triangles_;
  Tree tree_;
  double area_ = 0;
};

}  // namespace

std::unique_ptr<AnalyticSurface> makeMeshSurface(const TriangleMesh& mesh, const std::string& name) {
  return std::make_unique<MeshSurface>(mesh, name);
}

}  // namespace kitchenmap::sim
