#include "core/cloud.h"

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

}  // namespace kitchenmap
