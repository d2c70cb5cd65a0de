#include "core/matrix_io.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/atomic_file.h"
#include "core/detail/cloud_builder.h"
#include "core/errors.h"

namespace kitchenmap {

Eigen::Matrix4d readTransformFile(const std::string& path) {
  const std::vector<std::string> words = detail::splitWords([&] {
    std::string bytes = detail::readFileBytes(path);
    for (char& c : bytes)
      if (c == '\n') c = ' ';
    return bytes;
  }());
  if (words.size() != 16) throw InputError(path, "a transform file needs 16 numbers (4 rows of 4), found " + std::to_string(words.size()));
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i) {
    char* end = nullptr;
    m(i / 4, i % 4) = std::strtod(words[i].c_str(), &end);
    if (*end != '\0' || !std::isfinite(m(i / 4, i % 4))) throw InputError(path, "'" + words[i] + "' is not a finite number");
  }
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  const bool rigid = m.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1), 1e-9) &&
                     (r * r.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-4 && r.determinant() > 0;
  if (!rigid) throw InputError(path, "not a rigid transform (rotation must be orthonormal, last row 0 0 0 1)");
  return m;
}

std::string formatTransform(const Eigen::Matrix4d& m) {
  std::ostringstream out;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.17g", m(r, c));
      out << (c ? " " : "") << buf;
    }
    out << '\n';
  }
  return out.str();
}

void writeTransformFile(const std::string& path, const Eigen::Matrix4d& transform) {
  writeFileAtomically(path, [&](std::ostream& out) { out << formatTransform(transform); });
}

}  // namespace kitchenmap
