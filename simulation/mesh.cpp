#include "simulation/mesh.h"

#include <cmath>

namespace kitchenmap::sim {

void TriangleMesh::append(const TriangleMesh& other, const Eigen::Isometry3d& pose, int part) {
  const int offset = int(vertices.size());
  for (const Eigen::Vector3d& v : other.vertices) vertices.push_back(pose * v);
  for (const Eigen::Vector3i& f : other.faces) {
    faces.push_back(f + Eigen::Vector3i::Constant(offset));
    face_part.push_back(part);
  }
}

Face faceOf(const TriangleMesh& mesh, const Eigen::Vector3i& face) {
  const Eigen::Vector3d& a = mesh.vertices[std::size_t(face[0])];
  const Eigen::Vector3d& b = mesh.vertices[std::size_t(face[1])];
  const Eigen::Vector3d& c = mesh.vertices[std::size_t(face[2])];
  return {a, b, c, (b - a).cross(c - a)};
}

TriangleMesh makeBox(const Eigen::Vector3d& extents) {
  TriangleMesh m;
  const Eigen::Vector3d h = extents / 2;
  for (int i = 0; i < 8; ++i) m.vertices.push_back({(i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z()});
  // Two triangles per side, counter-clockwise seen from outside.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.faces.push_back({q[0], q[1], q[2]});
    m.faces.push_back({q[0], q[2], q[3]});
  }
  m.face_part.assign(m.faces.size(), 0);
  return m;
}

TriangleMesh makeCylinder(double radius, double height, int segments, double top_radius) {
  if (top_radius < 0) top_radius = radius;
  TriangleMesh m;
  for (int i = 0; i < segments; ++i) {
    const double a = 2 * M_PI * i / segments;
    m.vertices.push_back({radius * std::cos(a), radius * std::sin(a), 0});
    m.vertices.push_back({top_radius * std::cos(a), top_radius * std::sin(a), height});
  }
  const int bottom = int(m.vertices.size()), top = bottom + 1;
  m.vertices.push_back({0, 0, 0});
  m.vertices.push_back({0, 0, height});
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    m.faces.push_back({2 * i, 2 * j, 2 * j + 1});
    m.faces.push_back({2 * i, 2 * j + 1, 2 * i + 1});
    m.faces.push_back({bottom, 2 * j, 2 * i});
    m.faces.push_back({top, 2 * i + 1, 2 * j + 1});
  }
  m.face_part.assign(m.faces.size(), 0);
  return m;
}

Eigen::AlignedBox3d bounds(const TriangleMesh& mesh) {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& v : mesh.vertices) box.extend(v);
  return box;
}

}  // namespace kitchenmap::sim
