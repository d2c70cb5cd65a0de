// Every kind of bad input gets an InputError that names the file and says what is wrong.
#include <gtest/gtest.h>

#include <fstream>

#include "core/cloud_io.h"
#include "core/errors.h"
#include "core/session.h"
#include "tests/support/test_support.h"

namespace kitchenmap {
namespace {
using test::ScratchDir;
using test::writeText;

// Expects readCloud(path) to throw an InputError whose message names `path` and contains `problem`.
void expectBadCloud(const std::string& path, const std::string& problem) {
  try {
    readCloud(path);
    FAIL() << "no error for " << path;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(problem), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
  }
}

std::string headerXyz(std::size_t points, const std::string& data) {
  return "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " + std::to_string(points) +
         "\nHEIGHT 1\nPOINTS " + std::to_string(points) + "\nDATA " + data + "\n";
}

TEST(BadInput, MissingFile) { expectBadCloud("/nonexistent/cloud.pcd", "cannot open"); }

TEST(BadInput, EmptyFile) {
  ScratchDir d;
  writeText(d.file("empty.pcd"), "");
  expectBadCloud(d.file("empty.pcd"), "empty");
}

TEST(BadInput, NotAPcd) {
  ScratchDir d;
  writeText(d.file("junk.pcd"), "hello world\nthis is not a cloud\n");
  expectBadCloud(d.file("junk.pcd"), "not a valid PCD");
}

TEST(BadInput, TruncatedBinaryPcd) {
  ScratchDir d;
  std::string bytes = headerXyz(10, "binary") + std::string(10 * 12 - 5, '\0');
  writeText(d.file("short.pcd"), bytes);
  expectBadCloud(d.file("short.pcd"), "truncated");
}

TEST(BadInput, TruncatedCompressedPcdFromARealFile) {
  ScratchDir d;
  const std::string real = test::readText(test::sharedData("real/table_scene_lms400.pcd"));
  writeText(d.file("cut.pcd"), real.substr(0, real.size() / 2));
  expectBadCloud(d.file("cut.pcd"), "truncated");
}

TEST(BadInput, CorruptedCompressedPcd) {
  ScratchDir d;
  std::string real = test::readText(test::sharedData("pcl-oracles/milk_color.pcd"));
  const std::size_t data = real.find("DATA binary_compressed\n") + 23;
  for (std::size_t i = data + 8; i < data + 400; i += 7) real[i] = static_cast<char>(real[i] ^ 0x5a);
  writeText(d.file("corrupt.pcd"), real);
  expectBadCloud(d.file("corrupt.pcd"), "corrupted");
}

TEST(BadInput, HeaderWithInconsistentSizes) {
  ScratchDir d;
  writeText(d.file("h.pcd"), "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n0 0 0\n");
  expectBadCloud(d.file("h.pcd"), "different lengths");
  writeText(d.file("wh.pcd"), "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nHEIGHT 2\nPOINTS 5\nDATA ascii\n");
  expectBadCloud(d.file("wh.pcd"), "POINTS");
}

TEST(BadInput, AsciiDataShorterThanHeader) {
  ScratchDir d;
  writeText(d.file("a.pcd"), headerXyz(3, "ascii") + "0 0 0\n1 1 1\n");
  expectBadCloud(d.file("a.pcd"), "declares 3 points");
  writeText(d.file("b.pcd"), headerXyz(2, "ascii") + "0 0 0\n1 1\n");
  expectBadCloud(d.file("b.pcd"), "row 2");
}

TEST(BadInput, NoFinitePoint) {
  ScratchDir d;
  writeText(d.file("nan.pcd"), headerXyz(2, "ascii") + "nan nan nan\nnan 0 0\n");
  expectBadCloud(d.file("nan.pcd"), "no finite point");
}

TEST(BadInput, TruncatedAndMalformedPly) {
  ScratchDir d;
  writeText(d.file("t.ply"), "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n1 1 1\n");
  expectBadCloud(d.file("t.ply"), "truncated");
  writeText(d.file("m.ply"), "ply\nformat ascii 1.0\nelement vertex 1\nproperty float32x x\nend_header\n0\n");
  expectBadCloud(d.file("m.ply"), "unknown property type");
  writeText(d.file("n.ply"), "not a ply\n");
  expectBadCloud(d.file("n.ply"), "not a PLY");
  const std::string real = test::readText(test::sharedData("real/open3d/frag_115.ply"));
  writeText(d.file("cut.ply"), real.substr(0, real.size() / 3));
  expectBadCloud(d.file("cut.ply"), "truncated");
}

TEST(BadInput, UnknownExtension) {
  ScratchDir d;
  writeText(d.file("c.obj"), "v 0 0 0\n");
  expectBadCloud(d.file("c.obj"), "unknown point cloud format");
}

void expectBadSession(const std::string& dir, const std::string& names, const std::string& problem) {
  try {
    readSession(dir);
    FAIL() << "no error for " << dir;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(names), std::string::npos) << what;
    EXPECT_NE(what.find(problem), std::string::npos) << what;
  }
}

TEST(BadInput, MalformedSessionManifest) {
  ScratchDir d;
  writeText(d.file("session.json"), "{\"scans\": [ {\"file\": ");
  expectBadSession(d.path(), "session.json", "not valid JSON");
  writeText(d.file("session.json"), R"({"format": "kitchenmap-session/1", "scans": []})");
  expectBadSession(d.path(), "session.json", "non-empty array");
  writeText(d.file("s.pcd"), headerXyz(1, "ascii") + "0 0 0\n");
  writeText(d.file("session.json"), R"({"scans": [{"file": "s.pcd", "sensor_pose": {"translation": [0, 0], "quaternion_xyzw": [0, 0, 0, 1]}}]})");
  expectBadSession(d.path(), "scans[0].sensor_pose.translation", "3 numbers");
  writeText(d.file("session.json"), R"({"scans": [{"file": "s.pcd", "state": "ajar"}]})");
  expectBadSession(d.path(), "scans[0].state", "closed");
}

TEST(BadInput, SessionNamesAMissingScan) {
  ScratchDir d;
  writeText(d.file("session.json"), R"({"format": "kitchenmap-session/1", "units": "m", "scans": [{"file": "gone.pcd"}]})");
  expectBadSession(d.path(), "gone.pcd", "does not exist");
}

TEST(BadInput, EmptySessionDirectory) {
  ScratchDir d;
  expectBadSession(d.path(), d.path(), "not a scan session");
  expectBadSession(d.file("missing"), "missing", "does not exist");
}

}  // namespace
}  // namespace kitchenmap
