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

// A face's corners and the cross product of its edges: normal to it (right-handed in the order
// of its corners) and twice its area long.
struct Face {
  Eigen::Vector3d a, b, c, cross;
  double area() const { return cross.norm() / 2; }
};
Face faceOf(const TriangleMesh& mesh, const Eigen::Vector3i& face);

// A box of the given full extents, centred at the origin, outward-facing triangles.
TriangleMesh makeBox(const Eigen::Vector3d& extents);
// A closed cylinder around z from z = 0 to `height`; `top_radius` != `radius` makes a frustum.
TriangleMesh makeCylinder(double radius, double height, int segments = 24, double top_radius = -1);

// Bounding box of the mesh's vertices.
Eigen::AlignedBox3d bounds(const TriangleMesh& mesh);

}  // namespace kitchenmap::sim
