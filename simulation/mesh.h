#pragma once
// Triangle meshes of simulated scenes: each triangle belongs to a part (a front, a table top, an
// object...), which is what a simulated point's ground-truth label names.
#include <vector>

#include <Eigen/Geometry>

namespace kitchenmap::sim {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> faces;
  std::vector<int> face_part;  // one per face

  std::size_t size() const { return faces.size(); }
  // Appends `other` moved by `pose`, its faces belonging to `part`.
  void append(const TriangleMesh& other, const Eigen::Isometry3d& pose, int part);
};

// A box of the given full extents, centred at the origin, outward-facing triangles.
TriangleMesh makeBox(const Eigen::Vector3d& extents);
// A closed cylinder around z from z = 0 to `height`; `top_radius` != `radius` makes a frustum.
TriangleMesh makeCylinder(double radius, double height, int segments = 24, double top_radius = -1);

// Bounding box of the mesh's vertices.
Eigen::AlignedBox3d bounds(const TriangleMesh& mesh);

}  // namespace kitchenmap::sim
