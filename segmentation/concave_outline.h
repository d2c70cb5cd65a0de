#pragma once
// The concave outline of a planar piece's points (Rusu et al.: a table's top polygon is its
// concave hull): the outer boundary of their alpha shape (CGAL), simplified by Douglas-Peucker.
// Notches and bays wider than about twice the alpha radius show; narrower gaps are bridged.
#include <vector>

#include <Eigen/Core>

namespace kitchenmap {

// Counter-clockwise; the loop enclosing the largest area when the shape falls apart. Fewer than
// three points, or points on a line, give an empty outline.
std::vector<Eigen::Vector2d> concaveOutline(const std::vector<Eigen::Vector2d>& points, double alpha_radius, double tolerance);

}  // namespace kitchenmap
