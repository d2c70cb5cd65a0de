#pragma once
// A triangle mesh as a surface with known geometry: uniform samples over its area, and the exact
// distance of any point to it (CGAL's AABB tree), so that real object meshes serve as ground
// truth beside the analytic surfaces.
#include <memory>
#include <string>

#include "simulation/mesh.h"
#include "simulation/surfaces.h"

namespace kitchenmap::sim {

// `mesh` is copied.
std::unique_ptr<AnalyticSurface> makeMeshSurface(const TriangleMesh& mesh, const std::string& name);

}  // namespace kitchenmap::sim
