#pragma once
// Triangle meshes of simulated scenes: each triangle belongs to a part (a front, a table top, an
// object...), which is what a simulated point's ground-truth label names.
#include <string>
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

// A Wavefront OBJ file's triangles (polygons fanned), normalised as object meshes come: units
// guessed from the size (a largest side above 2 is centimetres, above 20 millimetres), the up
// axis taken as z when the model stands on z = 0, else y when it stands on y = 0, and moved to
// stand centred on z = 0. InputError naming the file when unreadable or without faces.
TriangleMesh readObjStanding(const std::string& path);

// Bounding box of the mesh's vertices.
Eigen::AlignedBox3d bounds(const TriangleMesh& mesh);

}  // namespace kitchenmap::sim
