#include "core/color.h"

#include <cmath>

namespace kitchenmap {
namespace {

float linearise(std::uint8_t channel) {
  const float c = channel / 255.0f;
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

// The CIELAB companding function f(t) of CIE 15.
float labCompand(float t) {
  constexpr float kEpsilon = 216.0f / 24389.0f;
  constexpr float kKappa = 24389.0f / 27.0f;
  return t > kEpsilon ? std::cbrt(t) : (kKappa * t + 16.0f) / 116.0f;
}

}  // namespace

Eigen::Vector3f srgbToLab(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  const Eigen::Vector3f rgb(linearise(r), linearise(g), linearise(b));
  Eigen::Matrix3f to_xyz;  // sRGB primaries, D65
  to_xyz << 0.4124564f, 0.3575761f, 0.1804375f,
            0.2126729f, 0.7151522f, 0.0721750f,
            0.0193339f, 0.1191920f, 0.9503041f;
  const Eigen::Vector3f white(0.95047f, 1.0f, 1.08883f);
  const Eigen::Vector3f xyz = (to_xyz * rgb).cwiseQuotient(white);
  const float fx = labCompand(xyz.x()), fy = labCompand(xyz.y()), fz = labCompand(xyz.z());
  return {116.0f * fy - 16.0f, 500.0f * (fx - fy), 200.0f * (fy - fz)};
}

}  // namespace kitchenmap
