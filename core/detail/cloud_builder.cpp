#include "core/detail/cloud_builder.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/errors.h"

namespace kitchenmap::detail {

std::string readFileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open file (missing or unreadable)");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  std::string bytes = buffer.str();
  if (bytes.empty()) throw InputError(path, "file is empty");
  return bytes;
}

CloudBuilder::CloudBuilder(std::string path, PointFields fields, std::vector<std::string> file_fields,
                           std::uint32_t width, std::uint32_t height)
    : path_(std::move(path)) {
  data_.fields = fields;
  data_.file_fields = std::move(file_fields);
  data_.width = width;
  data_.height = height;
  data_.cloud.reserve(std::size_t(width) * height);
}

void CloudBuilder::add(const RawPoint& raw) {
  const std::uint32_t index = next_index_++;
  if (!std::isfinite(raw.x) || !std::isfinite(raw.y) || !std::isfinite(raw.z)) {
    ++data_.dropped_nonfinite;
    return;
  }
  Point p;
  p.x = raw.x;
  p.y = raw.y;
  p.z = raw.z;
  p.r = raw.r;
  p.g = raw.g;
  p.b = raw.b;
  p.a = 255;
  p.normal_x = raw.normal_x;
  p.normal_y = raw.normal_y;
  p.normal_z = raw.normal_z;
  p.curvature = raw.curvature;
  data_.cloud.push_back(p);
  data_.file_index.push_back(index);
  if (data_.fields.intensity) data_.intensity.push_back(raw.intensity);
  if (data_.fields.label) data_.label.push_back(raw.label);
}

CloudData CloudBuilder::finish() {
  if (data_.cloud.empty()) throw InputError(path_, "no finite point in the cloud");
  data_.cloud.width = static_cast<std::uint32_t>(data_.cloud.size());
  data_.cloud.height = 1;
  data_.cloud.is_dense = true;
  return std::move(data_);
}

std::vector<std::string> splitWords(const std::string& line) {
  std::vector<std::string> words;
  std::string word;
  for (char c : line) {
    if (c == ' ' || c == '\t' || c == ',' || c == '\r' || c == '\n') {
      if (!word.empty()) words.push_back(std::move(word));
      word.clear();
    } else {
      word.push_back(c);
    }
  }
  if (!word.empty()) words.push_back(std::move(word));
  return words;
}

bool LineCursor::next(std::vector<std::string>& words) {
  if (pos_ >= bytes_.size()) return false;
  std::size_t eol = bytes_.find('\n', pos_);
  if (eol == std::string::npos) eol = bytes_.size();
  words = splitWords(bytes_.substr(pos_, eol - pos_));
  pos_ = std::min(eol + 1, bytes_.size());
  ++line_;
  return true;
}

}  // namespace kitchenmap::detail
