#pragma once
// 4x4 transforms in text files: 4 lines of 4 numbers, row-major, source frame -> target frame.
#include <string>

#include <Eigen/Core>

namespace kitchenmap {

// InputError when the file is missing, malformed, or not a rigid transform (bottom row 0 0 0 1,
// orthonormal rotation within 1e-4).
Eigen::Matrix4d readTransformFile(const std::string& path);
// Atomic; full double precision.
void writeTransformFile(const std::string& path, const Eigen::Matrix4d& transform);
// The same text as the file holds.
std::string formatTransform(const Eigen::Matrix4d& transform);

}  // namespace kitchenmap
