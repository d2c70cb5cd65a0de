#include "core/session.h"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/cloud_io.h"
#include "core/errors.h"
#include "core/json_file.h"
#include "core/pose_json.h"

namespace kitchenmap {
namespace fs = std::filesystem;
namespace {

constexpr const char* kSessionFormat = "kitchenmap-session/1";

bool isCloudFile(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".pcd" || ext == ".ply";
}

Session listDirectory(const std::string& directory) {
  Session s;
  s.directory = directory;
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(directory))
    if (entry.is_regular_file() && isCloudFile(entry.path())) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  if (names.empty()) throw InputError(directory, "no session.json and no .pcd or .ply files: not a scan session");
  for (const std::string& name : names) s.scans.push_back({name, (fs::path(directory) / name).string(), std::nullopt, FrontState::Closed});
  return s;
}

FrontState parseState(const nlohmann::json& scan, const std::string& where) {
  if (!scan.contains("state") || scan["state"].is_null()) return FrontState::Closed;
  const auto& s = scan["state"];
  if (s == "closed") return FrontState::Closed;
  if (s == "open") return FrontState::Open;
  throw InputError(where + ".state", "must be \"closed\" or \"open\"");
}

ScanEntry parseScan(const nlohmann::json& scan, const std::string& directory, const std::string& where) {
  if (!scan.is_object() || !scan.contains("file") || !scan["file"].is_string())
    throw InputError(where, "each scan needs a \"file\" string");
  ScanEntry e;
  e.file = scan["file"].get<std::string>();
  e.path = (fs::path(directory) / e.file).string();
  if (!fs::is_regular_file(e.path)) throw InputError(e.path, "scan file named in session.json does not exist");
  if (scan.contains("sensor_pose") && !scan["sensor_pose"].is_null())
    e.sensor_pose = poseFromJson(scan["sensor_pose"], where + ".sensor_pose");
  e.state = parseState(scan, where);
  return e;
}

Eigen::Vector4d parseGroundPlane(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 4) throw InputError(where, "must be [a, b, c, d]");
  Eigen::Vector4d plane;
  for (int i = 0; i < 4; ++i) {
    if (!j[i].is_number()) throw InputError(where, "must hold numbers only");
    plane[i] = j[i].get<double>();
  }
  const double n = plane.head<3>().norm();
  if (!(n > 1e-9)) throw InputError(where, "normal (a, b, c) is zero");
  return plane / n;
}

Session parseManifest(const std::string& directory, const std::string& manifest_path) {
  const nlohmann::json j = readJsonObject(manifest_path);
  if (j.contains("format") && j["format"] != kSessionFormat)
    throw InputError(manifest_path, std::string("unsupported format (expected \"") + kSessionFormat + "\")");
  if (j.contains("units") && j["units"] != "m") throw InputError(manifest_path, "units must be \"m\"");
  if (!j.contains("scans") || !j["scans"].is_array() || j["scans"].empty())
    throw InputError(manifest_path, "\"scans\" must be a non-empty array");
  Session s;
  s.directory = directory;
  s.has_manifest = true;
  for (std::size_t i = 0; i < j["scans"].size(); ++i)
    s.scans.push_back(parseScan(j["scans"][i], directory, manifest_path + ": scans[" + std::to_string(i) + "]"));
  if (j.contains("ground_plane") && !j["ground_plane"].is_null())
    s.ground_plane = parseGroundPlane(j["ground_plane"], manifest_path + ": ground_plane");
  return s;
}

}  // namespace

Session readSession(const std::string& directory) {
  if (!fs::exists(directory)) throw InputError(directory, "session directory does not exist");
  if (!fs::is_directory(directory)) throw InputError(directory, "is not a directory (a session is a directory)");
  const std::string manifest = (fs::path(directory) / "session.json").string();
  return fs::exists(manifest) ? parseManifest(directory, manifest) : listDirectory(directory);
}

Scan loadScan(const ScanEntry& entry) { return {entry, readCloud(entry.path)}; }

}  // namespace kitchenmap
