#pragma once
// Reading and writing point clouds: PCD (ascii, binary, binary_compressed), PLY (ascii and
// binary, extra elements ignored) and plain XYZ text, chosen by file extension.
#include <cstdint>
#include <string>
#include <vector>

#include "core/cloud.h"

namespace kitchenmap {

// A per-point integer column written after the standard fields (e.g. "label", "edge").
struct ExtraField {
  std::string name;
  std::vector<std::int32_t> values;  // one per point
};

// Reads a cloud; NaN/Inf points are dropped and counted. Throws InputError naming the file and
// the problem for a missing, empty, truncated or malformed file, or one without a finite point.
CloudData readCloud(const std::string& path);

// Writes the meaningful fields of `data` plus `extra` (.pcd: binary PCD; .ply: binary PLY),
// atomically. The cloud is written unorganised (height 1).
void writeCloud(const std::string& path, const CloudData& data, const std::vector<ExtraField>& extra = {});

// The format-specific readers, for callers that know the format regardless of extension.
CloudData readPcd(const std::string& path);
CloudData readPly(const std::string& path);
CloudData readXyz(const std::string& path);
void writePcd(const std::string& path, const CloudData& data, const std::vector<ExtraField>& extra = {});
void writePly(const std::string& path, const CloudData& data, const std::vector<ExtraField>& extra = {});

}  // namespace kitchenmap
