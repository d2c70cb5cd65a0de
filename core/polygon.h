#pragma once
// Simple polygons in the plane: area, centroid, point inside.
#include <vector>

#include <Eigen/Core>

namespace kitchenmap {

// Twice the signed area: positive when counter-clockwise.
double doubleSignedArea(const std::vector<Eigen::Vector2d>& polygon);

// The centroid of the polygon's area (its vertices' mean when it has none).
Eigen::Vector2d areaCentroid(const std::vector<Eigen::Vector2d>& polygon);

// Whether `p` lies inside (crossing number; convex or not).
bool insidePolygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p);

}  // namespace kitchenmap
