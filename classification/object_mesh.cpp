#include "classification/object_mesh.h"

#include <array>
#include <iterator>
#include <vector>

#include <CGAL/Advancing_front_surface_reconstruction.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace kitchenmap {

sim::TriangleMesh reconstructSurface(const Cloud& points) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  sim::TriangleMesh mesh;
  if (points.size() < 4) return mesh;
  std::vector<Kernel::Point_3> input;
  for (const Point& p : points) input.emplace_back(p.x, p.y, p.z);
  std::vector<std::array<std::size_t, 3>> facets;
  CGAL::advancing_front_surface_reconstruction(input.begin(), input.end(), std::back_inserter(facets));
  for (const Point& p : points) mesh.vertices.push_back(p.getVector3fMap().cast<double>());
  for (const auto& f : facets) mesh.faces.push_back({int(f[0]), int(f[1]), int(f[2])});
  mesh.face_part.assign(mesh.faces.size(), 0);
  return mesh;
}

}  // namespace kitchenmap
