#include "tests/support/test_support.h"

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

namespace kitchenmap::test {
namespace fs = std::filesystem;

std::string sharedData(const std::string& relative) { return std::string(KITCHENMAP_SHARED_DATA) + "/" + relative; }
std::string projectData(const std::string& relative) { return std::string(KITCHENMAP_DATA_DIR) + "/" + relative; }

ScratchDir::ScratchDir() {
  static std::atomic<int> counter{0};
  path_ = (fs::temp_directory_path() / ("kitchenmap-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++))).string();
  fs::remove_all(path_);
  fs::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ignored;
  fs::remove_all(path_, ignored);
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Cloud planeGrid(int side, float spacing) {
  Cloud c;
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) {
      Point p;
      p.x = i * spacing;
      p.y = j * spacing;
      p.z = 0;
      c.push_back(p);
    }
  return c;
}

double rotationAngleDegrees(const Eigen::Matrix3d& r) {
  const double c = std::clamp((r.trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c) * 180.0 / M_PI;
}

}  // namespace kitchenmap::test
