#include "core/ply_format.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <map>

#include "core/detail/cloud_builder.h"
#include "core/errors.h"

namespace kitchenmap {
namespace {

// Canonical short name and size in bytes of a PLY value type; size 0 when unknown.
std::pair<std::string, int> normaliseType(const std::string& t) {
  static const std::map<std::string, std::pair<std::string, int>> types = {
      {"char", {"char", 1}},     {"int8", {"char", 1}},     {"uchar", {"uchar", 1}},   {"uint8", {"uchar", 1}},
      {"short", {"short", 2}},   {"int16", {"short", 2}},   {"ushort", {"ushort", 2}}, {"uint16", {"ushort", 2}},
      {"int", {"int", 4}},       {"int32", {"int", 4}},     {"uint", {"uint", 4}},     {"uint32", {"uint", 4}},
      {"float", {"float", 4}},   {"float32", {"float", 4}}, {"double", {"double", 8}}, {"float64", {"double", 8}}};
  auto it = types.find(t);
  return it == types.end() ? std::pair<std::string, int>{"", 0} : it->second;
}

int typeSize(const std::string& t) { return normaliseType(t).second; }

// Reads values from the body in the file's encoding; every read checks for the end of data.
class BodyReader {
 public:
  BodyReader(const std::string& path, const std::string& bytes, std::size_t start, const std::string& format)
      : path_(path), bytes_(bytes), pos_(start), ascii_(format == "ascii"), swap_(format == "binary_big_endian") {}

  double read(const std::string& type) { return ascii_ ? readWord() : readBinary(type); }

 private:
  double readWord() {
    while (pos_ < bytes_.size() && std::isspace(static_cast<unsigned char>(bytes_[pos_]))) ++pos_;
    if (pos_ >= bytes_.size()) truncated();
    const char* begin = bytes_.data() + pos_;
    char* end = nullptr;
    const double v = std::strtod(begin, &end);
    if (end == begin) throw InputError(path_, "malformed PLY data: '" + std::string(begin, std::min<std::size_t>(12, bytes_.size() - pos_)) + "' is not a number");
    pos_ += static_cast<std::size_t>(end - begin);
    return v;
  }

  double readBinary(const std::string& type) {
    const int size = typeSize(type);
    if (pos_ + size > bytes_.size()) truncated();
    unsigned char b[8];
    std::memcpy(b, bytes_.data() + pos_, size);
    pos_ += size;
    if (swap_) std::reverse(b, b + size);
    if (type == "char") return static_cast<std::int8_t>(b[0]);
    if (type == "uchar") return b[0];
    if (type == "short") { std::int16_t v; std::memcpy(&v, b, 2); return v; }
    if (type == "ushort") { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
    if (type == "int") { std::int32_t v; std::memcpy(&v, b, 4); return v; }
    if (type == "uint") { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
    if (type == "float") { float v; std::memcpy(&v, b, 4); return v; }
    double v;
    std::memcpy(&v, b, 8);
    return v;
  }

  [[noreturn]] void truncated() const { throw InputError(path_, "truncated: PLY data ends before all elements were read"); }

  const std::string& path_;
  const std::string& bytes_;
  std::size_t pos_;
  bool ascii_;
  bool swap_;
};

PlyProperty parseProperty(const std::string& path, const std::vector<std::string>& w) {
  PlyProperty p;
  if (w.size() == 5 && w[1] == "list") {
    p.is_list = true;
    p.count_type = normaliseType(w[2]).first;
    p.type = normaliseType(w[3]).first;
    p.name = w[4];
    if (p.count_type.empty() || p.type.empty()) throw InputError(path, "malformed PLY header: unknown list type in 'property list'");
    return p;
  }
  if (w.size() != 3) throw InputError(path, "malformed PLY header: bad 'property' line");
  p.type = normaliseType(w[1]).first;
  p.name = w[2];
  if (p.type.empty()) throw InputError(path, "malformed PLY header: unknown property type '" + w[1] + "'");
  return p;
}

std::size_t parseHeader(const std::string& path, const std::string& bytes, PlyData& ply) {
  detail::LineCursor lines(bytes, 0);
  std::vector<std::string> w;
  bool first = true;
  while (lines.next(w)) {
    if (first) {
      if (w.size() != 1 || w[0] != "ply") throw InputError(path, "not a PLY file (no 'ply' magic line)");
      first = false;
      continue;
    }
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "format") {
      if (w.size() < 2 || (w[1] != "ascii" && w[1] != "binary_little_endian" && w[1] != "binary_big_endian"))
        throw InputError(path, "malformed PLY header: unknown format");
      ply.format = w[1];
    } else if (w[0] == "element") {
      if (w.size() != 3) throw InputError(path, "malformed PLY header: bad 'element' line");
      PlyElement e;
      e.name = w[1];
      char* end = nullptr;
      e.count = std::strtoull(w[2].c_str(), &end, 10);
      if (*end != '\0' || w[2][0] == '-') throw InputError(path, "malformed PLY header: element count '" + w[2] + "'");
      ply.elements.push_back(e);
    } else if (w[0] == "property") {
      if (ply.elements.empty()) throw InputError(path, "malformed PLY header: property before any element");
      ply.elements.back().properties.push_back(parseProperty(path, w));
    } else if (w[0] == "end_header") {
      if (ply.format.empty()) throw InputError(path, "malformed PLY header: no format line");
      return lines.offset();
    } else {
      throw InputError(path, "malformed PLY header: unexpected line starting with '" + w[0] + "'");
    }
  }
  throw InputError(path, first ? "not a PLY file (no 'ply' magic line)" : "malformed PLY header: no end_header");
}

void readElement(const std::string& path, BodyReader& body, PlyElement& e, bool store) {
  if (store) {
    e.loaded = true;
    e.scalars.assign(e.properties.size(), {});
    e.list_values.assign(e.properties.size(), {});
    e.list_offsets.assign(e.properties.size(), {});
    for (std::size_t p = 0; p < e.properties.size(); ++p) {
      if (e.properties[p].is_list) e.list_offsets[p].push_back(0);
      else e.scalars[p].reserve(e.count);
    }
  }
  for (std::size_t i = 0; i < e.count; ++i) {
    for (std::size_t p = 0; p < e.properties.size(); ++p) {
      const PlyProperty& prop = e.properties[p];
      if (!prop.is_list) {
        const double v = body.read(prop.type);
        if (store) e.scalars[p].push_back(v);
        continue;
      }
      const double n = body.read(prop.count_type);
      if (n < 0 || n > 1e6) throw InputError(path, "malformed PLY data: bad list length in element '" + e.name + "'");
      for (int k = 0; k < static_cast<int>(n); ++k) {
        const double v = body.read(prop.type);
        if (store) e.list_values[p].push_back(v);
      }
      if (store) e.list_offsets[p].push_back(e.list_values[p].size());
    }
  }
}

}  // namespace

int PlyElement::find(const std::string& property) const {
  for (std::size_t i = 0; i < properties.size(); ++i)
    if (properties[i].name == property) return static_cast<int>(i);
  return -1;
}

const PlyElement* PlyData::find(const std::string& element) const {
  for (const PlyElement& e : elements)
    if (e.name == element) return &e;
  return nullptr;
}

PlyData parsePly(const std::string& path, const std::set<std::string>& load) {
  const std::string bytes = detail::readFileBytes(path);
  PlyData ply;
  const std::size_t start = parseHeader(path, bytes, ply);
  BodyReader body(path, bytes, start, ply.format);
  for (PlyElement& e : ply.elements) readElement(path, body, e, load.count(e.name) > 0);
  return ply;
}

}  // namespace kitchenmap
