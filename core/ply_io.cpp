// Point clouds from and to PLY files, on top of the generic PLY parser.
#include <cmath>
#include <sstream>

#include "core/atomic_file.h"
#include "core/cloud_io.h"
#include "core/detail/cloud_builder.h"
#include "core/detail/columns.h"
#include "core/errors.h"
#include "core/ply_format.h"

namespace kitchenmap {
namespace {

int findAny(const PlyElement& e, std::initializer_list<const char*> names) {
  for (const char* n : names) {
    const int i = e.find(n);
    if (i >= 0 && !e.properties[i].is_list) return i;
  }
  return -1;
}

std::uint8_t toByte(double v, bool unit_range) {
  const double scaled = unit_range ? v * 255.0 : v;
  return static_cast<std::uint8_t>(std::lround(std::clamp(scaled, 0.0, 255.0)));
}

}  // namespace

CloudData readPly(const std::string& path) {
  const PlyData ply = parsePly(path, {"vertex"});
  const PlyElement* v = ply.find("vertex");
  if (!v) throw InputError(path, "PLY file has no vertex element");
  const int x = findAny(*v, {"x"}), y = findAny(*v, {"y"}), z = findAny(*v, {"z"});
  if (x < 0 || y < 0 || z < 0) throw InputError(path, "PLY vertex element has no x, y and z properties");
  const int r = findAny(*v, {"red", "r", "diffuse_red"}), g = findAny(*v, {"green", "g", "diffuse_green"}),
            b = findAny(*v, {"blue", "b", "diffuse_blue"});
  const int nx = findAny(*v, {"nx", "normal_x"}), ny = findAny(*v, {"ny", "normal_y"}), nz = findAny(*v, {"nz", "normal_z"});
  const int curvature = findAny(*v, {"curvature"}), intensity = findAny(*v, {"intensity", "scalar_intensity"}),
            label = findAny(*v, {"label"});
  PointFields fields;
  fields.color = r >= 0 && g >= 0 && b >= 0;
  fields.normals = nx >= 0 && ny >= 0 && nz >= 0;
  fields.curvature = curvature >= 0;
  fields.intensity = intensity >= 0;
  fields.label = label >= 0;
  // Colours stored as floats are in [0, 1] by convention.
  const bool unit_color = fields.color && (v->properties[r].type == "float" || v->properties[r].type == "double");
  std::vector<std::string> names;
  for (const PlyProperty& p : v->properties) names.push_back(p.name);
  detail::CloudBuilder builder(path, fields, names, static_cast<std::uint32_t>(v->count), 1);
  for (std::size_t i = 0; i < v->count; ++i) {
    detail::RawPoint p;
    p.x = static_cast<float>(v->scalars[x][i]);
    p.y = static_cast<float>(v->scalars[y][i]);
    p.z = static_cast<float>(v->scalars[z][i]);
    if (fields.color) {
      p.r = toByte(v->scalars[r][i], unit_color);
      p.g = toByte(v->scalars[g][i], unit_color);
      p.b = toByte(v->scalars[b][i], unit_color);
    }
    if (fields.normals) {
      p.normal_x = static_cast<float>(v->scalars[nx][i]);
      p.normal_y = static_cast<float>(v->scalars[ny][i]);
      p.normal_z = static_cast<float>(v->scalars[nz][i]);
    }
    if (fields.curvature) p.curvature = static_cast<float>(v->scalars[curvature][i]);
    if (fields.intensity) p.intensity = static_cast<float>(v->scalars[intensity][i]);
    if (fields.label) p.label = static_cast<std::uint32_t>(v->scalars[label][i]);
    builder.add(p);
  }
  return builder.finish();
}

void writePly(const std::string& path, const CloudData& data, const std::vector<ExtraField>& extra) {
  const std::vector<detail::OutColumn> cols = detail::outputColumns(data, extra, detail::ColorLayout::ThreeBytes);
  std::ostringstream header;
  header << "ply\nformat binary_little_endian 1.0\ncomment written by kitchenmap\nelement vertex " << data.cloud.size() << '\n';
  for (const detail::OutColumn& c : cols) header << "property " << c.ply_type << ' ' << c.name << '\n';
  header << "end_header\n";
  const std::string body = detail::packRows(cols, data.cloud.size());
  writeFileAtomically(path, [&](std::ostream& out) {
    out << header.str();
    out.write(body.data(), static_cast<std::streamsize>(body.size()));
  });
}

}  // namespace kitchenmap
