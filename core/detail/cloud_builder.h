#pragma once
// Shared by the file readers: reads a file's bytes, and assembles the finite points of a file
// into a CloudData, whatever format they came from.
#include <cstdint>
#include <string>
#include <vector>

#include "core/cloud.h"

namespace kitchenmap::detail {

// The whole file; InputError when it cannot be opened or is empty.
std::string readFileBytes(const std::string& path);

// One point as a reader decodes it, before NaN/Inf points are dropped.
struct RawPoint {
  float x = 0, y = 0, z = 0;
  std::uint8_t r = 0, g = 0, b = 0;
  float normal_x = 0, normal_y = 0, normal_z = 0;
  float curvature = 0;
  float intensity = 0;
  std::uint32_t label = 0;
};

class CloudBuilder {
 public:
  CloudBuilder(std::string path, PointFields fields, std::vector<std::string> file_fields,
               std::uint32_t width, std::uint32_t height);
  void add(const RawPoint& p);  // in file order
  // InputError when no point was finite.
  CloudData finish();

 private:
  std::string path_;
  CloudData data_;
  std::uint32_t next_index_ = 0;
};

// Splits a text line on blanks, tabs, commas and a trailing '\r'.
std::vector<std::string> splitWords(const std::string& line);

// Reads text one line at a time from a start offset, split into words.
class LineCursor {
 public:
  LineCursor(const std::string& bytes, std::size_t start) : bytes_(bytes), pos_(start) {}
  // The next line's words (possibly none); false at the end of the text.
  bool next(std::vector<std::string>& words);
  std::size_t lineNumber() const { return line_; }  // of the line last read, from 1
  std::size_t offset() const { return pos_; }       // just past the line last read

 private:
  const std::string& bytes_;
  std::size_t pos_;
  std::size_t line_ = 0;
};

}  // namespace kitchenmap::detail
