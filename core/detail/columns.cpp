#include "core/detail/columns.h"

#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace kitchenmap::detail {
namespace {

template <typename T>
OutColumn column(std::string name, char pcd_type, std::string ply_type, std::function<T(std::size_t)> value) {
  return {std::move(name), pcd_type, std::move(ply_type), static_cast<int>(sizeof(T)),
          [value](std::size_t i, char* out) {
            const T v = value(i);
            std::memcpy(out, &v, sizeof(T));
          }};
}

OutColumn floatColumn(std::string name, std::function<float(std::size_t)> value) {
  return column<float>(std::move(name), 'F', "float", std::move(value));
}

}  // namespace

std::vector<OutColumn> outputColumns(const CloudData& d, const std::vector<ExtraField>& extra, ColorLayout color) {
  const Cloud& c = d.cloud;
  std::vector<OutColumn> cols = {floatColumn("x", [&c](std::size_t i) { return c[i].x; }),
                                 floatColumn("y", [&c](std::size_t i) { return c[i].y; }),
                                 floatColumn("z", [&c](std::size_t i) { return c[i].z; })};
  if (d.fields.normals) {
    cols.push_back(floatColumn(color == ColorLayout::ThreeBytes ? "nx" : "normal_x", [&c](std::size_t i) { return c[i].normal_x; }));
    cols.push_back(floatColumn(color == ColorLayout::ThreeBytes ? "ny" : "normal_y", [&c](std::size_t i) { return c[i].normal_y; }));
    cols.push_back(floatColumn(color == ColorLayout::ThreeBytes ? "nz" : "normal_z", [&c](std::size_t i) { return c[i].normal_z; }));
  }
  if (d.fields.color && color == ColorLayout::PackedFloat)
    cols.push_back(floatColumn("rgb", [&c](std::size_t i) { return c[i].rgb; }));
  if (d.fields.color && color == ColorLayout::ThreeBytes) {
    cols.push_back(column<std::uint8_t>("red", 'U', "uchar", [&c](std::size_t i) { return c[i].r; }));
    cols.push_back(column<std::uint8_t>("green", 'U', "uchar", [&c](std::size_t i) { return c[i].g; }));
    cols.push_back(column<std::uint8_t>("blue", 'U', "uchar", [&c](std::size_t i) { return c[i].b; }));
  }
  if (d.fields.curvature) cols.push_back(floatColumn("curvature", [&c](std::size_t i) { return c[i].curvature; }));
  if (d.fields.intensity) cols.push_back(floatColumn("intensity", [&d](std::size_t i) { return d.intensity[i]; }));
  if (d.fields.label)
    cols.push_back(column<std::uint32_t>("label", 'U', "uint", [&d](std::size_t i) { return d.label[i]; }));
  for (const ExtraField& e : extra) {
    if (e.values.size() != c.size())
      throw std::logic_error("extra field '" + e.name + "' has " + std::to_string(e.values.size()) + " values for " +
                             std::to_string(c.size()) + " points");
    cols.push_back(column<std::int32_t>(e.name, 'I', "int", [&e](std::size_t i) { return e.values[i]; }));
  }
  return cols;
}

std::string packRows(const std::vector<OutColumn>& columns, std::size_t points) {
  std::size_t row = 0;
  for (const OutColumn& c : columns) row += c.size;
  std::string body(points * row, '\0');
  for (std::size_t i = 0; i < points; ++i) {
    char* out = &body[i * row];
    for (const OutColumn& c : columns) {
      c.put(i, out);
      out += c.size;
    }
  }
  return body;
}

}  // namespace kitchenmap::detail
