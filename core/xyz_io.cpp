// Plain text clouds: one point a line, "x y z", "x y z intensity", "x y z r g b" (0-255) or
// "x y z nx ny nz"; blanks, tabs or commas between values; '#' starts a comment line.
#include <cmath>

#include "core/cloud_io.h"
#include "core/detail/cloud_builder.h"
#include "core/errors.h"

namespace kitchenmap {
namespace {

std::vector<std::vector<double>> parseRows(const std::string& path, const std::string& bytes) {
  std::vector<std::vector<double>> rows;
  detail::LineCursor lines(bytes, 0);
  std::vector<std::string> words;
  while (lines.next(words)) {
    const std::size_t line_no = lines.lineNumber();
    if (words.empty() || words[0][0] == '#') continue;
    std::vector<double> row;
    for (const std::string& w : words) {
      char* end = nullptr;
      row.push_back(std::strtod(w.c_str(), &end));
      if (*end != '\0') throw InputError(path, "line " + std::to_string(line_no) + ": '" + w + "' is not a number");
    }
    if (row.size() != 3 && row.size() != 4 && row.size() != 6)
      throw InputError(path, "line " + std::to_string(line_no) + " has " + std::to_string(row.size()) + " values (3, 4 or 6 expected)");
    if (!rows.empty() && row.size() != rows.front().size())
      throw InputError(path, "line " + std::to_string(line_no) + " has " + std::to_string(row.size()) + " values, earlier lines " +
                                 std::to_string(rows.front().size()));
    rows.push_back(std::move(row));
  }
  if (rows.empty()) throw InputError(path, "no points in the file");
  return rows;
}

// Six columns are colour when every value of the last three is a whole number in 0..255.
bool lastThreeAreColour(const std::vector<std::vector<double>>& rows) {
  for (const auto& row : rows)
    for (int c = 3; c < 6; ++c)
      if (!(row[c] >= 0 && row[c] <= 255 && row[c] == std::floor(row[c]))) return false;
  return true;
}

}  // namespace

CloudData readXyz(const std::string& path) {
  const std::vector<std::vector<double>> rows = parseRows(path, detail::readFileBytes(path));
  const std::size_t columns = rows.front().size();
  PointFields fields;
  fields.intensity = columns == 4;
  fields.color = columns == 6 && lastThreeAreColour(rows);
  fields.normals = columns == 6 && !fields.color;
  detail::CloudBuilder builder(path, fields, {}, static_cast<std::uint32_t>(rows.size()), 1);
  for (const auto& row : rows) {
    detail::RawPoint p;
    p.x = static_cast<float>(row[0]);
    p.y = static_cast<float>(row[1]);
    p.z = static_cast<float>(row[2]);
    if (fields.intensity) p.intensity = static_cast<float>(row[3]);
    if (fields.color) {
      p.r = static_cast<std::uint8_t>(row[3]);
      p.g = static_cast<std::uint8_t>(row[4]);
      p.b = static_cast<std::uint8_t>(row[5]);
    }
    if (fields.normals) {
      p.normal_x = static_cast<float>(row[3]);
      p.normal_y = static_cast<float>(row[4]);
      p.normal_z = static_cast<float>(row[5]);
    }
    builder.add(p);
  }
  return builder.finish();
}

}  // namespace kitchenmap
