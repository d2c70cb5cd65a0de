#include "simulation/mesh_io.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/ply_format.h"

namespace kitchenmap::sim {
namespace {

std::string extensionOf(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return e;
}

// Adds a polygon as a fan of triangles.
void addPolygon(TriangleMesh& m, const std::vector<int>& polygon) {
  for (std::size_t k = 2; k < polygon.size(); ++k) m.faces.push_back({polygon[0], polygon[k - 1], polygon[k]});
}

TriangleMesh readObj(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open");
  TriangleMesh m;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "v") {
      Eigen::Vector3d v;
      if (!(words >> v.x() >> v.y() >> v.z())) throw InputError(path, "malformed vertex line '" + line + "'");
      m.vertices.push_back(v);
    } else if (key == "f") {
      std::vector<int> polygon;
      for (std::string item; words >> item;) {
        const int index = std::atoi(item.c_str());  // "7", "7/3", "7//2", "7/3/2" -> 7
        if (index == 0) throw InputError(path, "malformed face line '" + line + "'");
        polygon.push_back(index < 0 ? int(m.vertices.size()) + index : index - 1);
      }
      addPolygon(m, polygon);
    }
  }
  return m;
}

TriangleMesh readPly(const std::string& path) {
  const PlyData ply = parsePly(path, {"vertex", "face"});
  const PlyElement* vertex = ply.find("vertex");
  const PlyElement* face = ply.find("face");
  if (!vertex || !face) throw InputError(path, "a PLY mesh needs vertex and face elements");
  const int x = vertex->find("x"), y = vertex->find("y"), z = vertex->find("z");
  int indices = face->find("vertex_indices");
  if (indices < 0) indices = face->find("vertex_index");
  if (x < 0 || y < 0 || z < 0 || indices < 0 || !face->properties[indices].is_list)
    throw InputError(path, "PLY mesh without x, y, z or vertex_indices");
  TriangleMesh m;
  for (std::size_t i = 0; i < vertex->count; ++i)
    m.vertices.push_back({vertex->scalars[x][i], vertex->scalars[y][i], vertex->scalars[z][i]});
  const auto& values = face->list_values[indices];
  const auto& offsets = face->list_offsets[indices];
  for (std::size_t f = 0; f < face->count; ++f) {
    std::vector<int> polygon;
    for (std::size_t k = offsets[f]; k < offsets[f + 1]; ++k) polygon.push_back(int(values[k]));
    addPolygon(m, polygon);
  }
  return m;
}

// The next token of an OFF file, skipping comments.
bool offToken(std::istream& in, std::string& token) {
  while (in >> token) {
    if (token[0] != '#') return true;
    std::string rest;
    std::getline(in, rest);
  }
  return false;
}

TriangleMesh readOff(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open");
  std::string token;
  if (!offToken(in, token) || token.find("OFF") == std::string::npos) throw InputError(path, "not an OFF file");
  const auto number = [&]() {
    if (!offToken(in, token)) throw InputError(path, "truncated OFF file");
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (*end) throw InputError(path, "malformed number '" + token + "'");
    return v;
  };
  const long vertices = long(number()), faces = long(number());
  number();  // edges
  if (vertices < 0 || faces < 0) throw InputError(path, "negative counts");
  TriangleMesh m;
  for (long i = 0; i < vertices; ++i) {
    const double vx = number(), vy = number(), vz = number();
    m.vertices.push_back({vx, vy, vz});
  }
  for (long f = 0; f < faces; ++f) {
    const long n = long(number());
    std::vector<int> polygon;
    for (long k = 0; k < n; ++k) polygon.push_back(int(number()));
    std::string rest;
    std::getline(in, rest);  // per-face colours, if any
    addPolygon(m, polygon);
  }
  return m;
}

// STL triangles as separate corners, welded by exact position.
void addStlTriangle(TriangleMesh& m, std::map<std::array<double, 3>, int>& index, const Eigen::Vector3d corners[3]) {
  Eigen::Vector3i f;
  for (int k = 0; k < 3; ++k) {
    const std::array<double, 3> key{corners[k].x(), corners[k].y(), corners[k].z()};
    auto [it, added] = index.emplace(key, int(m.vertices.size()));
    if (added) m.vertices.push_back(corners[k]);
    f[k] = it->second;
  }
  m.faces.push_back(f);
}

TriangleMesh readStl(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  TriangleMesh m;
  std::map<std::array<double, 3>, int> index;
  std::uint32_t count = 0;
  if (bytes.size() >= 84) std::memcpy(&count, bytes.data() + 80, 4);
  if (bytes.size() >= 84 && bytes.size() == 84 + std::size_t(count) * 50) {  // binary
    for (std::uint32_t t = 0; t < count; ++t) {
      Eigen::Vector3d corners[3];
      for (int k = 0; k < 3; ++k) {
        float xyz[3];
        std::memcpy(xyz, bytes.data() + 84 + std::size_t(t) * 50 + 12 + 12 * k, 12);
        corners[k] = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
      }
      addStlTriangle(m, index, corners);
    }
    return m;
  }
  if (bytes.compare(0, 5, "solid") != 0) throw InputError(path, "neither binary nor ascii STL");
  std::istringstream text(bytes);
  std::string word;
  std::vector<Eigen::Vector3d> corners;
  while (text >> word) {
    if (word != "vertex") continue;
    Eigen::Vector3d v;
    if (!(text >> v.x() >> v.y() >> v.z())) throw InputError(path, "malformed vertex");
    corners.push_back(v);
    if (corners.size() == 3) {
      addStlTriangle(m, index, corners.data());
      corners.clear();
    }
  }
  return m;
}

}  // namespace

bool isMeshFile(const std::string& path) {
  const std::string e = extensionOf(path);
  return e == ".obj" || e == ".ply" || e == ".off" || e == ".stl";
}

TriangleMesh readMesh(const std::string& path) {
  const std::string e = extensionOf(path);
  TriangleMesh m = e == ".obj" ? readObj(path)
                 : e == ".ply" ? readPly(path)
                 : e == ".off" ? readOff(path)
                 : e == ".stl" ? readStl(path)
                               : throw InputError(path, "not a mesh file (.obj, .ply, .off or .stl)");
  for (const Eigen::Vector3i& f : m.faces)
    for (int k = 0; k < 3; ++k)
      if (f[k] < 0 || f[k] >= int(m.vertices.size())) throw InputError(path, "face index out of range");
  for (const Eigen::Vector3d& v : m.vertices)
    if (!v.allFinite()) throw InputError(path, "non-finite vertex");
  if (m.faces.empty()) throw InputError(path, "no faces");
  m.face_part.assign(m.faces.size(), 0);
  return m;
}

void standUpright(TriangleMesh& m, const MeshNormalisation& how) {
  Eigen::AlignedBox3d box = bounds(m);
  const double largest = box.sizes().maxCoeff();
  const double unit = how.scale > 0 ? how.scale : largest > 20 ? 0.001 : largest > 2 ? 0.01 : 1.0;
  const auto stands_on = [&](int axis) { return std::abs(box.min()[axis]) < 0.05 * box.sizes()[axis]; };
  const bool y_up = how.up == MeshNormalisation::Up::Y || (how.up == MeshNormalisation::Up::Auto && !stands_on(2) && stands_on(1));
  if (y_up)
    for (Eigen::Vector3d& v : m.vertices) v = Eigen::Vector3d(v.x(), -v.z(), v.y());
  box = bounds(m);
  const Eigen::Vector3d base(box.center().x(), box.center().y(), box.min().z());
  for (Eigen::Vector3d& v : m.vertices) v = (v - base) * unit;
}

TriangleMesh readMeshStanding(const std::string& path, const MeshNormalisation& how) {
  TriangleMesh m = readMesh(path);
  standUpright(m, how);
  return m;
}

void writePlyMesh(const std::string& path, const TriangleMesh& mesh) {
  writeFileAtomically(path, [&](std::ostream& out) {
    out << "ply\nformat binary_little_endian 1.0\nelement vertex " << mesh.vertices.size()
        << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << mesh.faces.size()
        << "\nproperty list uchar int vertex_indices\nend_header\n";
    for (const Eigen::Vector3d& v : mesh.vertices) {
      const float xyz[3] = {float(v.x()), float(v.y()), float(v.z())};
      out.write(reinterpret_cast<const char*>(xyz), sizeof xyz);
    }
    for (const Eigen::Vector3i& f : mesh.faces) {
      const std::uint8_t n = 3;
      const std::int32_t idx[3] = {f[0], f[1], f[2]};
      out.write(reinterpret_cast<const char*>(&n), 1);
      out.write(reinterpret_cast<const char*>(idx), sizeof idx);
    }
  });
}

}  // namespace kitchenmap::sim
