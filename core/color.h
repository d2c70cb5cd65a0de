#pragma once
// Colour in a perceptually uniform space: Euclidean distances between CIELAB colours approximate
// perceived differences, which is what a colour dimension of a correspondence search or a colour
// histogram needs (sRGB distances are not).
#include <cstdint>

#include <Eigen/Core>

namespace kitchenmap {

// sRGB (0-255 per channel, D65 white) -> CIELAB: L in [0, 100], a and b roughly in [-128, 128].
Eigen::Vector3f srgbToLab(std::uint8_t r, std::uint8_t g, std::uint8_t b);

}  // namespace kitchenmap
