#pragma once
// CGAL's AABB tree over a mesh's triangles, shared by the ray caster and the mesh surface.
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include "simulation/mesh.h"

namespace kitchenmap::sim::detail {

using Kernel = CGAL::Simple_cartesian<double>;
using Triangle = Kernel::Triangle_3;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, std::vector<Triangle>::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

inline Kernel::Point_3 cgalPoint(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

inline Triangle cgalTriangle(const TriangleMesh& mesh, const Eigen::Vector3i& face) {
  return {cgalPoint(mesh.vertices[std::size_t(face[0])]), cgalPoint(mesh.vertices[std::size_t(face[1])]),
          cgalPoint(mesh.vertices[std::size_t(face[2])])};
}

// Builds `tree` over `triangles`, which must outlive it and not move.
inline void buildTree(const std::vector<Triangle>& triangles, Tree& tree) {
  tree.insert(triangles.begin(), triangles.end());
  tree.build();
  tree.accelerate_distance_queries();
}

}  // namespace kitchenmap::sim::detail
