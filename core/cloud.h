#pragma once
// The harmonised point model every stage works on: xyz, colour, normal and curvature in one
// precompiled PCL point type, plus the per-point attributes and provenance a file may carry.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace kitchenmap {

using Point = pcl::PointXYZRGBNormal;
using Cloud = pcl::PointCloud<Point>;

// Which optional attributes carry information (xyz always does). A colourless laser scan still
// has the rgb member in every Point; `color == false` says it means nothing.
struct PointFields {
  bool color = false;
  bool normals = false;
  bool curvature = false;
  bool intensity = false;
  bool label = false;
};

// A cloud as read from one file: only its finite points, and what maps them back to the file.
struct CloudData {
  Cloud cloud;                            // finite points, in file order
  PointFields fields;                     // which attributes are meaningful
  std::vector<float> intensity;           // one per point when fields.intensity
  std::vector<std::uint32_t> label;       // one per point when fields.label
  std::vector<std::uint32_t> file_index;  // position of each point among the file's points
  // A fused model's scans behind each point (bit k mod 64: scan k of the session); empty when not
  // known, as for a cloud read from a file.
  std::vector<std::uint64_t> views;
  std::uint32_t width = 0;                // as stored; height > 1 means organised
  std::uint32_t height = 0;
  std::size_t dropped_nonfinite = 0;      // NaN/Inf points left out
  std::vector<std::string> file_fields;   // field names as the file has them

  std::size_t size() const { return cloud.size(); }
  std::size_t filePointCount() const { return std::size_t(width) * height; }
};

// A cloud that came from no file (generated, or computed), xyz only meaningful, each point its
// own position.
CloudData fromCloud(const Cloud& cloud);

// No points, but the same fields and file provenance as `data`.
CloudData emptyLike(const CloudData& data);

// Keeps the points whose flag is set, with their attributes and file positions.
CloudData selectPoints(const CloudData& data, const std::vector<bool>& keep);
CloudData selectPoints(const CloudData& data, const std::vector<std::uint32_t>& indices);

// Every point of the file `data` was read from, in file order and with its width and height:
// the finite points where they were, NaN points where the file had non-finite ones. Intensity
// and label follow (0 for the NaN points). `per_point` values (one per finite point) are laid out
// the same way into `file_values`, with `fill` for the NaN points.
CloudData inFileLayout(const CloudData& data);
std::vector<std::int32_t> inFileLayout(const CloudData& data, const std::vector<std::int32_t>& per_point, std::int32_t fill);

}  // namespace kitchenmap
