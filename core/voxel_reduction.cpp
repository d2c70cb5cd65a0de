#include "core/voxel_reduction.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "core/errors.h"

namespace kitchenmap {
namespace {

using VoxelKey = std::array<std::int64_t, 3>;

struct Accumulator {
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  Eigen::Vector3d rgb = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  double curvature = 0, intensity = 0;
  std::size_t count = 0;
  std::uint32_t first = 0;
  std::map<std::uint32_t, std::size_t> labels;
  std::uint64_t views = 0;
};

void addPoint(Accumulator& a, const CloudData& d, std::uint32_t i) {
  const Point& p = d.cloud[i];
  if (a.count == 0) a.first = i;
  ++a.count;
  a.xyz += p.getVector3fMap().cast<double>();
  a.rgb += Eigen::Vector3d(p.r, p.g, p.b);
  if (std::isfinite(p.normal_x)) a.normal += p.getNormalVector3fMap().cast<double>();
  if (std::isfinite(p.curvature)) a.curvature += p.curvature;
  if (d.fields.intensity) a.intensity += d.intensity[i];
  if (d.fields.label) ++a.labels[d.label[i]];
  if (!d.views.empty()) a.views |= d.views[i];
}

void emitCentroid(const Accumulator& a, const CloudData& in, CloudData& out) {
  const double n = double(a.count);
  Point p = in.cloud[a.first];
  p.getVector3fMap() = (a.xyz / n).cast<float>();
  const Eigen::Vector3d rgb = a.rgb / n;
  p.r = static_cast<std::uint8_t>(std::lround(rgb.x()));
  p.g = static_cast<std::uint8_t>(std::lround(rgb.y()));
  p.b = static_cast<std::uint8_t>(std::lround(rgb.z()));
  if (a.normal.norm() > 0) p.getNormalVector3fMap() = a.normal.normalized().cast<float>();
  p.curvature = static_cast<float>(a.curvature / n);
  out.cloud.push_back(p);
  out.file_index.push_back(in.file_index[a.first]);
  if (in.fields.intensity) out.intensity.push_back(static_cast<float>(a.intensity / n));
  if (in.fields.label)
    out.label.push_back(std::max_element(a.labels.begin(), a.labels.end(),
                                         [](const auto& x, const auto& y) { return x.second < y.second; })->first);
  if (!in.views.empty()) out.views.push_back(a.views);
}

}  // namespace

CloudData reduceToVoxelCentroids(const CloudData& in, const VoxelParams& params) {
  if (!(params.leaf_size > 0)) throw InputError("leaf_size", "must be positive");
  const float inverse = static_cast<float>(1.0 / params.leaf_size);
  std::vector<std::pair<VoxelKey, std::uint32_t>> keyed(in.cloud.size());
  for (std::size_t i = 0; i < in.cloud.size(); ++i) {
    const Point& p = in.cloud[i];
    keyed[i] = {{static_cast<std::int64_t>(std::floor(p.x * inverse)), static_cast<std::int64_t>(std::floor(p.y * inverse)),
                 static_cast<std::int64_t>(std::floor(p.z * inverse))},
                static_cast<std::uint32_t>(i)};
  }
  // Sorting groups each voxel's points together (z-major order, deterministic).
  std::sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) {
    return std::tie(a.first[2], a.first[1], a.first[0], a.second) < std::tie(b.first[2], b.first[1], b.first[0], b.second);
  });
  CloudData out = emptyLike(in);
  for (std::size_t begin = 0; begin < keyed.size();) {
    Accumulator a;
    std::size_t end = begin;
    for (; end < keyed.size() && keyed[end].first == keyed[begin].first; ++end) addPoint(a, in, keyed[end].second);
    emitCentroid(a, in, out);
    begin = end;
  }
  out.cloud.width = static_cast<std::uint32_t>(out.cloud.size());
  out.cloud.height = 1;
  out.cloud.is_dense = true;
  return out;
}

}  // namespace kitchenmap
