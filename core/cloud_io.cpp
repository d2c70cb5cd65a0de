#include "core/cloud_io.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "core/errors.h"

namespace kitchenmap {
namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

}  // namespace

CloudData readCloud(const std::string& path) {
  if (std::filesystem::is_directory(path)) throw InputError(path, "is a directory, not a point cloud file");
  const std::string ext = lowerExtension(path);
  if (ext == ".pcd") return readPcd(path);
  if (ext == ".ply") return readPly(path);
  if (ext == ".xyz" || ext == ".txt" || ext == ".pts" || ext == ".csv") return readXyz(path);
  throw InputError(path, "unknown point cloud format '" + ext + "' (expected .pcd, .ply, .xyz or .txt)");
}

void writeCloud(const std::string& path, const CloudData& data, const std::vector<ExtraField>& extra) {
  const std::string ext = lowerExtension(path);
  if (ext == ".pcd") return writePcd(path, data, extra);
  if (ext == ".ply") return writePly(path, data, extra);
  throw InputError(path, "cannot write '" + ext + "' files (use .pcd or .ply)");
}

}  // namespace kitchenmap
