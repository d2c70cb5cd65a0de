#pragma once
// Ray casting on a triangle mesh (CGAL's AABB tree): the first surface a sensor ray hits.
#include <memory>
#include <optional>

#include <Eigen/Core>

#include "simulation/mesh.h"

namespace kitchenmap::sim {

struct Hit {
  double range = 0;              // metres along the (unit) ray
  std::size_t face = 0;          // index into the mesh's faces
  Eigen::Vector3d normal;        // unit normal of that face (either side)
};

class Raycaster {
 public:
  explicit Raycaster(const TriangleMesh& mesh);  // the mesh must outlive the caster
  ~Raycaster();
  // Thread-safe.
  std::optional<Hit> cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double max_range) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kitchenmap::sim
