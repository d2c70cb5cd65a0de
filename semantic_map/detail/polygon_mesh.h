#pragma once
// A planar part's mesh (a front's rectangle, a table's or shelf's concave outline): CGAL's
// constrained Delaunay triangulation of the outline in its own plane, the faces inside kept.
#include <vector>

#include <Eigen/Core>

#include "simulation/mesh.h"

namespace kitchenmap {

// `outline`: a simple polygon in 3D, near one plane (Newell's normal). Fewer than 3 points give an
// empty mesh.
sim::TriangleMesh triangulatePolygon(const std::vector<Eigen::Vector3d>& outline);

}  // namespace kitchenmap
