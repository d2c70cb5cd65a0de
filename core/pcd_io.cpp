// PCD reading (ascii, binary, binary_compressed) with full validation of header and data sizes,
// and binary PCD writing.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <sstream>

#include <pcl/io/lzf.h>

#include "core/atomic_file.h"
#include "core/cloud_io.h"
#include "core/detail/cloud_builder.h"
#include "core/detail/columns.h"
#include "core/errors.h"

namespace kitchenmap {
namespace {

struct PcdField {
  std::string name;
  int size = 4;
  char type = 'F';
  int count = 1;
  std::size_t offset = 0;  // byte offset inside one point (binary layout)
};

struct PcdHeader {
  std::vector<PcdField> fields;
  std::uint32_t width = 0;
  std::uint32_t height = 1;
  std::size_t points = 0;
  std::string data;
  std::size_t point_size = 0;
  std::size_t data_start = 0;

  int find(const std::string& name) const {
    for (std::size_t i = 0; i < fields.size(); ++i)
      if (fields[i].name == name) return static_cast<int>(i);
    return -1;
  }
};

std::uint64_t parseCount(const std::string& path, const std::string& key, const std::string& word) {
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(word.c_str(), &end, 10);
  if (word.empty() || *end != '\0' || errno != 0 || word[0] == '-')
    throw InputError(path, "malformed PCD header: " + key + " '" + word + "' is not a count");
  return v;
}

void checkFieldTypes(const std::string& path, const PcdHeader& h) {
  for (const PcdField& f : h.fields) {
    const bool size_ok = f.size == 1 || f.size == 2 || f.size == 4 || f.size == 8;
    const bool type_ok = (f.type == 'I' || f.type == 'U') ? size_ok : (f.type == 'F' && (f.size == 4 || f.size == 8));
    if (!type_ok)
      throw InputError(path, "malformed PCD header: field '" + f.name + "' has TYPE " + std::string(1, f.type) +
                                 " with SIZE " + std::to_string(f.size));
    if (f.count < 1) throw InputError(path, "malformed PCD header: field '" + f.name + "' has COUNT < 1");
  }
}

PcdHeader parseHeader(const std::string& path, const std::string& bytes) {
  PcdHeader h;
  std::vector<std::string> names, sizes, types, counts;
  bool have_width = false, have_points = false;
  detail::LineCursor lines(bytes, 0);
  std::vector<std::string> w;
  while (lines.next(w)) {
    if (w.empty() || w[0][0] == '#') continue;
    const std::string& key = w[0];
    const std::vector<std::string> args(w.begin() + 1, w.end());
    if (key == "VERSION" || key == "VIEWPOINT") continue;
    if (key == "FIELDS" || key == "COLUMNS") names = args;
    else if (key == "SIZE") sizes = args;
    else if (key == "TYPE") types = args;
    else if (key == "COUNT") counts = args;
    else if (key == "WIDTH" && args.size() == 1) { h.width = static_cast<std::uint32_t>(parseCount(path, key, args[0])); have_width = true; }
    else if (key == "HEIGHT" && args.size() == 1) h.height = static_cast<std::uint32_t>(parseCount(path, key, args[0]));
    else if (key == "POINTS" && args.size() == 1) { h.points = parseCount(path, key, args[0]); have_points = true; }
    else if (key == "DATA" && args.size() == 1) {
      h.data = args[0];
      h.data_start = lines.offset();
      break;
    } else {
      throw InputError(path, "not a valid PCD file (unexpected header line starting with '" + key.substr(0, 30) + "')");
    }
  }
  if (h.data.empty()) throw InputError(path, "not a valid PCD file (no DATA line in the header)");
  if (h.data != "ascii" && h.data != "binary" && h.data != "binary_compressed")
    throw InputError(path, "unsupported PCD DATA type '" + h.data + "'");
  if (names.empty()) throw InputError(path, "malformed PCD header: no FIELDS");
  if (counts.empty()) counts.assign(names.size(), "1");
  if (sizes.size() != names.size() || types.size() != names.size() || counts.size() != names.size())
    throw InputError(path, "malformed PCD header: FIELDS, SIZE, TYPE and COUNT have different lengths");
  for (std::size_t i = 0; i < names.size(); ++i) {
    PcdField f;
    f.name = names[i];
    f.size = static_cast<int>(parseCount(path, "SIZE", sizes[i]));
    f.type = types[i].size() == 1 ? types[i][0] : '?';
    f.count = static_cast<int>(parseCount(path, "COUNT", counts[i]));
    f.offset = h.point_size;
    h.point_size += std::size_t(f.size) * f.count;
    h.fields.push_back(f);
  }
  checkFieldTypes(path, h);
  if (!have_width && have_points) h.width = static_cast<std::uint32_t>(h.points), h.height = 1;
  if (!have_points) h.points = std::size_t(h.width) * h.height;
  if (std::size_t(h.width) * h.height != h.points)
    throw InputError(path, "malformed PCD header: WIDTH x HEIGHT = " + std::to_string(std::size_t(h.width) * h.height) +
                               " but POINTS = " + std::to_string(h.points));
  if (h.find("x") < 0 || h.find("y") < 0 || h.find("z") < 0)
    throw InputError(path, "PCD file has no x, y and z fields");
  return h;
}

double decodeNumber(const unsigned char* p, char type, int size) {
  switch (type) {
    case 'F':
      if (size == 4) { float v; std::memcpy(&v, p, 4); return v; }
      { double v; std::memcpy(&v, p, 8); return v; }
    case 'U':
      switch (size) {
        case 1: return *p;
        case 2: { std::uint16_t v; std::memcpy(&v, p, 2); return v; }
        case 4: { std::uint32_t v; std::memcpy(&v, p, 4); return v; }
        default: { std::uint64_t v; std::memcpy(&v, p, 8); return static_cast<double>(v); }
      }
    default:
      switch (size) {
        case 1: return static_cast<std::int8_t>(*p);
        case 2: { std::int16_t v; std::memcpy(&v, p, 2); return v; }
        case 4: { std::int32_t v; std::memcpy(&v, p, 4); return v; }
        default: { std::int64_t v; std::memcpy(&v, p, 8); return static_cast<double>(v); }
      }
  }
}

// Accessors to the first element of a field of point i, whatever the storage layout.
struct FieldAccess {
  std::function<double(std::size_t, int)> number;
  std::function<std::uint32_t(std::size_t, int)> bits32;  // raw 4 bytes, for packed colour
};

FieldAccess binaryAccess(const PcdHeader& h, const unsigned char* data, bool field_major) {
  // field_major: binary_compressed stores each field's values for all points contiguously.
  std::vector<std::size_t> block(h.fields.size(), 0);
  std::size_t base = 0;
  for (std::size_t f = 0; f < h.fields.size(); ++f) {
    block[f] = base;
    base += h.points * std::size_t(h.fields[f].size) * h.fields[f].count;
  }
  auto address = [&h, data, field_major, block](std::size_t i, int f) {
    const PcdField& fd = h.fields[f];
    return field_major ? data + block[f] + i * std::size_t(fd.size) * fd.count : data + i * h.point_size + fd.offset;
  };
  FieldAccess a;
  a.number = [&h, address](std::size_t i, int f) { return decodeNumber(address(i, f), h.fields[f].type, h.fields[f].size); };
  a.bits32 = [address](std::size_t i, int f) { std::uint32_t v; std::memcpy(&v, address(i, f), 4); return v; };
  return a;
}

std::vector<double> parseAsciiValues(const std::string& path, const PcdHeader& h, const std::string& bytes) {
  std::size_t per_point = 0;
  for (const PcdField& f : h.fields) per_point += f.count;
  std::vector<double> values;
  values.reserve(h.points * per_point);
  std::size_t rows = 0;
  detail::LineCursor lines(bytes, h.data_start);
  std::vector<std::string> w;
  while (lines.next(w)) {
    if (w.empty()) continue;
    if (rows == h.points) throw InputError(path, "more data rows than the header's POINTS " + std::to_string(h.points));
    if (w.size() != per_point)
      throw InputError(path, "data row " + std::to_string(rows + 1) + " has " + std::to_string(w.size()) +
                                 " values, the header declares " + std::to_string(per_point));
    for (const std::string& word : w) {
      char* end = nullptr;
      const double v = std::strtod(word.c_str(), &end);
      if (*end != '\0') throw InputError(path, "data row " + std::to_string(rows + 1) + ": '" + word + "' is not a number");
      values.push_back(v);
    }
    ++rows;
  }
  if (rows != h.points)
    throw InputError(path, "truncated: the header declares " + std::to_string(h.points) + " points, the data has " +
                               std::to_string(rows));
  return values;
}

FieldAccess asciiAccess(const PcdHeader& h, const std::vector<double>& values) {
  std::vector<std::size_t> column(h.fields.size(), 0);
  std::size_t per_point = 0;
  for (std::size_t f = 0; f < h.fields.size(); ++f) {
    column[f] = per_point;
    per_point += h.fields[f].count;
  }
  FieldAccess a;
  a.number = [&values, column, per_point](std::size_t i, int f) { return values[i * per_point + column[f]]; };
  a.bits32 = [&h, &values, column, per_point](std::size_t i, int f) -> std::uint32_t {
    const double v = values[i * per_point + column[f]];
    if (h.fields[f].type != 'F') return static_cast<std::uint32_t>(v);
    const float as_float = static_cast<float>(v);
    std::uint32_t bits;
    std::memcpy(&bits, &as_float, 4);
    return bits;
  };
  return a;
}

std::string decompress(const std::string& path, const PcdHeader& h, const std::string& bytes) {
  const std::size_t available = bytes.size() - h.data_start;
  if (available < 8) throw InputError(path, "truncated: binary_compressed data has no size header");
  std::uint32_t compressed = 0, uncompressed = 0;
  std::memcpy(&compressed, bytes.data() + h.data_start, 4);
  std::memcpy(&uncompressed, bytes.data() + h.data_start + 4, 4);
  const std::size_t expected = h.points * h.point_size;
  if (uncompressed != expected)
    throw InputError(path, "corrupted: compressed data unpacks to " + std::to_string(uncompressed) +
                               " bytes, the header needs " + std::to_string(expected));
  if (compressed > available - 8)
    throw InputError(path, "truncated: " + std::to_string(available - 8) + " bytes of compressed data, " +
                               std::to_string(compressed) + " declared");
  std::string out(expected, '\0');
  if (expected == 0) return out;
  const unsigned got = pcl::lzfDecompress(bytes.data() + h.data_start + 8, compressed, out.data(), uncompressed);
  if (got != uncompressed) throw InputError(path, "corrupted: compressed point data does not decompress");
  return out;
}

struct Roles {
  int x, y, z, rgb, rgba, nx, ny, nz, curvature, intensity, label;
};

Roles findRoles(const PcdHeader& h) {
  return {h.find("x"), h.find("y"), h.find("z"), h.find("rgb"), h.find("rgba"), h.find("normal_x"),
          h.find("normal_y"), h.find("normal_z"), h.find("curvature"), h.find("intensity"), h.find("label")};
}

CloudData assemble(const std::string& path, const PcdHeader& h, const FieldAccess& access) {
  const Roles r = findRoles(h);
  const int color = r.rgb >= 0 ? r.rgb : r.rgba;
  if (color >= 0 && h.fields[color].size != 4)
    throw InputError(path, "field '" + h.fields[color].name + "' must have SIZE 4");
  PointFields fields;
  fields.color = color >= 0;
  fields.normals = r.nx >= 0 && r.ny >= 0 && r.nz >= 0;
  fields.curvature = r.curvature >= 0;
  fields.intensity = r.intensity >= 0;
  fields.label = r.label >= 0;
  std::vector<std::string> names;
  for (const PcdField& f : h.fields) names.push_back(f.name);
  detail::CloudBuilder builder(path, fields, names, h.width, h.height);
  for (std::size_t i = 0; i < h.points; ++i) {
    detail::RawPoint p;
    p.x = static_cast<float>(access.number(i, r.x));
    p.y = static_cast<float>(access.number(i, r.y));
    p.z = static_cast<float>(access.number(i, r.z));
    if (fields.color) {
      const std::uint32_t packed = access.bits32(i, color);
      p.r = (packed >> 16) & 0xff;
      p.g = (packed >> 8) & 0xff;
      p.b = packed & 0xff;
    }
    if (fields.normals) {
      p.normal_x = static_cast<float>(access.number(i, r.nx));
      p.normal_y = static_cast<float>(access.number(i, r.ny));
      p.normal_z = static_cast<float>(access.number(i, r.nz));
    }
    if (fields.curvature) p.curvature = static_cast<float>(access.number(i, r.curvature));
    if (fields.intensity) p.intensity = static_cast<float>(access.number(i, r.intensity));
    if (fields.label) p.label = static_cast<std::uint32_t>(access.number(i, r.label));
    builder.add(p);
  }
  return builder.finish();
}

}  // namespace

CloudData readPcd(const std::string& path) {
  const std::string bytes = detail::readFileBytes(path);
  const PcdHeader h = parseHeader(path, bytes);
  if (h.data == "ascii") {
    const std::vector<double> values = parseAsciiValues(path, h, bytes);
    return assemble(path, h, asciiAccess(h, values));
  }
  if (h.data == "binary") {
    const std::size_t needed = h.points * h.point_size, available = bytes.size() - h.data_start;
    if (available < needed)
      throw InputError(path, "truncated: " + std::to_string(available) + " bytes of point data, the header needs " +
                                 std::to_string(needed));
    return assemble(path, h, binaryAccess(h, reinterpret_cast<const unsigned char*>(bytes.data() + h.data_start), false));
  }
  const std::string unpacked = decompress(path, h, bytes);
  return assemble(path, h, binaryAccess(h, reinterpret_cast<const unsigned char*>(unpacked.data()), true));
}

void writePcd(const std::string& path, const CloudData& data, const std::vector<ExtraField>& extra) {
  const std::vector<detail::OutColumn> cols = detail::outputColumns(data, extra, detail::ColorLayout::PackedFloat);
  const std::size_t n = data.cloud.size();
  std::ostringstream header;
  header << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS";
  for (const detail::OutColumn& c : cols) header << ' ' << c.name;
  header << "\nSIZE";
  for (const detail::OutColumn& c : cols) header << ' ' << c.size;
  header << "\nTYPE";
  for (const detail::OutColumn& c : cols) header << ' ' << c.pcd_type;
  header << "\nCOUNT";
  for (std::size_t i = 0; i < cols.size(); ++i) header << " 1";
  // An organised cloud (from inFileLayout) keeps its width and height.
  const bool organised = data.height > 1 && std::size_t(data.width) * data.height == n;
  header << "\nWIDTH " << (organised ? data.width : n) << "\nHEIGHT " << (organised ? data.height : 1u)
         << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n << "\nDATA binary\n";
  const std::string body = detail::packRows(cols, n);
  writeFileAtomically(path, [&](std::ostream& out) {
    out << header.str();
    out.write(body.data(), static_cast<std::streamsize>(body.size()));
  });
}

}  // namespace kitchenmap
