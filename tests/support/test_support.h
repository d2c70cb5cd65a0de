#pragma once
// Helpers shared by the test suites: where the data is, scratch directories, small clouds.
#include <string>

#include <Eigen/Geometry>

#include "core/cloud.h"

namespace kitchenmap::test {

// A file under ../shared/data (third-party real data, see its README).
std::string sharedData(const std::string& relative);
// A file under the project's data/.
std::string projectData(const std::string& relative);

// A fresh empty directory for one test, removed when the object dies.
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

void writeText(const std::string& path, const std::string& text);
std::string readText(const std::string& path);

// A square grid of side `side` points and `spacing` metres in the plane z = 0.
Cloud planeGrid(int side, float spacing);

// The angle in degrees of a rotation matrix (0 for the identity).
double rotationAngleDegrees(const Eigen::Matrix3d& r);

}  // namespace kitchenmap::test
