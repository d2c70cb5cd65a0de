#pragma once
// The per-point columns a writer emits, shared by the PCD and PLY writers.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "core/cloud_io.h"

namespace kitchenmap::detail {

struct OutColumn {
  std::string name;
  char pcd_type;         // 'F', 'U' or 'I'
  std::string ply_type;  // "float", "uchar", "uint", "int"
  int size;              // bytes
  std::function<void(std::size_t, char*)> put;  // writes point i's value
};

enum class ColorLayout { PackedFloat, ThreeBytes };

// The meaningful fields of `data`, then `extra`. References `data` and `extra`: keep them alive.
std::vector<OutColumn> outputColumns(const CloudData& data, const std::vector<ExtraField>& extra, ColorLayout color);

// Little-endian rows of all columns for `points` points.
std::string packRows(const std::vector<OutColumn>& columns, std::size_t points);

}  // namespace kitchenmap::detail
