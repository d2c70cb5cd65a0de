#include "core/cloud.h"

#include <algorithm>
#include <limits>

namespace kitchenmap {

CloudData fromCloud(const Cloud& cloud) {
  CloudData d;
  d.cloud = cloud;
  d.cloud.width = static_cast<std::uint32_t>(cloud.size());
  d.cloud.height = 1;
  d.width = d.cloud.width;
  d.height = 1;
  d.file_index.resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) d.file_index[i] = static_cast<std::uint32_t>(i);
  return d;
}

CloudData emptyLike(const CloudData& data) {
  CloudData out;
  out.fields = data.fields;
  out.width = data.width;
  out.height = data.height;
  out.dropped_nonfinite = data.dropped_nonfinite;
  out.file_fields = data.file_fields;
  return out;
}

CloudData selectPoints(const CloudData& data, const std::vector<std::uint32_t>& indices) {
  CloudData out = emptyLike(data);
  out.cloud.reserve(indices.size());
  out.file_index.reserve(indices.size());
  for (std::uint32_t i : indices) {
    out.cloud.push_back(data.cloud[i]);
    out.file_index.push_back(data.file_index[i]);
    if (data.fields.intensity) out.intensity.push_back(data.intensity[i]);
    if (data.fields.label) out.label.push_back(data.label[i]);
    if (!data.views.empty()) out.views.push_back(data.views[i]);
  }
  out.cloud.width = static_cast<std::uint32_t>(out.cloud.size());
  out.cloud.height = 1;
  out.cloud.is_dense = true;
  return out;
}

CloudData selectPoints(const CloudData& data, const std::vector<bool>& keep) {
  std::vector<std::uint32_t> indices;
  for (std::size_t i = 0; i < keep.size(); ++i)
    if (keep[i]) indices.push_back(static_cast<std::uint32_t>(i));
  return selectPoints(data, indices);
}

CloudData inFileLayout(const CloudData& data) {
  CloudData out = emptyLike(data);
  const std::size_t n = std::max(data.filePointCount(), data.size());
  Point nan;
  nan.x = nan.y = nan.z = std::numeric_limits<float>::quiet_NaN();
  nan.normal_x = nan.normal_y = nan.normal_z = nan.curvature = std::numeric_limits<float>::quiet_NaN();
  out.cloud.assign(n, nan);
  out.file_index.resize(n);
  for (std::size_t i = 0; i < n; ++i) out.file_index[i] = std::uint32_t(i);
  if (data.fields.intensity) out.intensity.assign(n, 0.f);
  if (data.fields.label) out.label.assign(n, 0);
  for (std::size_t i = 0; i < data.size(); ++i) {
    const std::uint32_t at = data.file_index[i];
    out.cloud[at] = data.cloud[i];
    if (data.fields.intensity) out.intensity[at] = data.intensity[i];
    if (data.fields.label) out.label[at] = data.label[i];
  }
  out.width = data.filePointCount() == n ? data.width : std::uint32_t(n);
  out.height = data.filePointCount() == n ? data.height : 1;
  out.cloud.width = out.width;
  out.cloud.height = out.height;
  out.cloud.is_dense = data.dropped_nonfinite == 0;
  out.dropped_nonfinite = 0;
  return out;
}

std::vector<std::int32_t> inFileLayout(const CloudData& data, const std::vector<std::int32_t>& per_point, std::int32_t fill) {
  std::vector<std::int32_t> out(std::max(data.filePointCount(), data.size()), fill);
  for (std::size_t i = 0; i < data.size(); ++i) out[data.file_index[i]] = per_point[i];
  return out;
}

}  // namespace kitchenmap
