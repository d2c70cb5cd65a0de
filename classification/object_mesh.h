#pragma once
// An object model's surface from its points (Rusu et al., section V): CGAL's advancing-front
// surface reconstruction, which interpolates the points (keeps them as vertices) and leaves
// holes where the sensor saw nothing, rather than inventing a closed surface.
#include "core/cloud.h"
#include "simulation/mesh.h"

namespace kitchenmap {

// Fewer than 4 points, or all in a plane too thin to tetrahedralise, give an empty mesh.
sim::TriangleMesh reconstructSurface(const Cloud& points);

}  // namespace kitchenmap
