#pragma once
// A PLY file parser (ascii, binary little/big endian; CRLF line ends; any elements), used by the
// cloud reader and by mesh readers. Elements that are not asked for are skipped, not stored.
#include <cstddef>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

namespace kitchenmap {

struct PlyProperty {
  std::string name;
  std::string type;        // value type ("float", "uchar", ...), normalised to the short names
  bool is_list = false;
  std::string count_type;  // for lists
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;
  bool loaded = false;
  // For a loaded element: scalar values as [property][instance] (empty for list properties),
  // and the list properties' values flattened with offsets [instance] .. [instance + 1].
  std::vector<std::vector<double>> scalars;
  std::vector<std::vector<double>> list_values;
  std::vector<std::vector<std::size_t>> list_offsets;

  int find(const std::string& property) const;
};

struct PlyData {
  std::string format;  // "ascii", "binary_little_endian", "binary_big_endian"
  std::vector<PlyElement> elements;
  const PlyElement* find(const std::string& element) const;
};

// Parses `path`, storing the values of the elements named in `load`. InputError on a missing,
// empty, truncated or malformed file.
PlyData parsePly(const std::string& path, const std::set<std::string>& load);

}  // namespace kitchenmap
