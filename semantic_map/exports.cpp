#include "semantic_map/exports.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Geometry>
#include <fcntl.h>
#include <octomap/OcTree.h>
#include <unistd.h>

#include "core/atomic_file.h"
#include "core/pose_json.h"
#include "semantic_map/detail/furniture_geometry.h"

namespace kitchenmap {
namespace {

std::string xyz(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << v.x() << ' ' << v.y() << ' ' << v.z();
  return s.str();
}

// A link whose box of `size` sits at `offset` from the link's origin, turned by `rpy`.
void linkWithBox(std::ostringstream& u, const std::string& name, const Eigen::Vector3d& size,
                 const Eigen::Vector3d& offset = Eigen::Vector3d::Zero(), const Eigen::Vector3d& rpy = Eigen::Vector3d::Zero()) {
  const std::string origin = "<origin xyz=\"" + xyz(offset) + "\" rpy=\"" + xyz(rpy) + "\"/>";
  const std::string geometry = "<geometry><box size=\"" + xyz(size) + "\"/></geometry>";
  u << "  <link name=\"" << name << "\">\n    <visual>" << origin << geometry << "</visual>\n    <collision>" << origin << geometry
    << "</collision>\n  </link>\n";
}

// A joint that fixes link `name` to the world at `at`, turned by `rpy`.
void fixedToWorld(std::ostringstream& u, const std::string& name, const Eigen::Vector3d& at,
                  const Eigen::Vector3d& rpy = Eigen::Vector3d::Zero()) {
  u << "  <joint name=\"" << name << "_fixed\" type=\"fixed\"><parent link=\"world\"/><child link=\"" << name
    << "\"/><origin xyz=\"" << xyz(at) << "\" rpy=\"" << xyz(rpy) << "\"/></joint>\n";
}

}  // namespace

namespace {

// Debian's OctoMap prints a progress word to stderr while writing; --quiet must mean quiet.
class StderrSilenced {
 public:
  StderrSilenced() : saved_(::dup(2)) {
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) ::dup2(null, 2), ::close(null);
  }
  ~StderrSilenced() {
    if (saved_ >= 0) ::dup2(saved_, 2), ::close(saved_);
  }

 private:
  int saved_;
};

}  // namespace

void writeObstacleOctomap(const std::string& path, const Cloud& points, const std::vector<bool>& skip, double resolution) {
  octomap::OcTree tree(resolution);
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!skip[i]) tree.updateNode(octomap::point3d(points[i].x, points[i].y, points[i].z), true, true);
  tree.updateInnerOccupancy();
  writeFileAtomically(path, [&](std::ostream& out) {
    const StderrSilenced quiet;
    tree.writeBinary(out);
  });
}

std::string kitchenUrdf(const nlohmann::json& map) {
  std::ostringstream u;
  u << "<?xml version=\"1.0\"?>\n<robot name=\"kitchen\">\n  <link name=\"world\"/>\n";
  for (const auto& f : map.at("furniture")) {
    const std::string id = f.at("id").get<std::string>(), cls = f.value("class", "");
    if (cls == "table" && f.contains("polygon")) {
      Eigen::AlignedBox3d box;
      for (const auto& p : f["polygon"]) box.extend(vectorFromJson(p));
      const double thickness = 0.03;
      linkWithBox(u, id, {std::max(box.sizes().x(), 0.01), std::max(box.sizes().y(), 0.01), thickness});
      Eigen::Vector3d at = box.center();
      at.z() -= thickness / 2;
      fixedToWorld(u, id, at);
    }
    if (cls == "obstacle") {
      const detail::ObstacleBox box(f);
      linkWithBox(u, id, box.size.cwiseMax(0.01));
      fixedToWorld(u, id, box.pose.translation(), detail::urdfRpy(box.pose.linear()));
    }
    if (!f.contains("front") || !f.contains("articulation")) continue;
    const detail::FrontGeometry g(f);
    const auto& a = f["articulation"];
    const bool revolute = a.value("type", "") == "revolute";
    // The joint sits on the hinge (doors) or at the front's centre (drawers), axes as the world's;
    // the link's box is the front panel, placed relative to the joint.
    const Eigen::Vector3d joint_at = revolute ? vectorFromJson(a.at("origin")) : g.centre;
    const Eigen::Vector3d axis = vectorFromJson(a.at("axis"));
    linkWithBox(u, id, {g.width, 0.02, g.height}, g.centre - joint_at, g.rpy());
    u << "  <joint name=\"" << id << "_" << (revolute ? "hinge" : "slide") << "\" type=\"" << (revolute ? "revolute" : "prismatic")
      << "\">\n    <parent link=\"world\"/><child link=\"" << id << "\"/>\n    <origin xyz=\"" << xyz(joint_at) << "\"/>\n"
      << "    <axis xyz=\"" << xyz(axis) << "\"/>\n    <limit lower=\"" << a["limits"][0].get<double>() << "\" upper=\""
      << a["limits"][1].get<double>() << "\" effort=\"10\" velocity=\"1\"/>\n  </joint>\n";
  }
  u << "</robot>\n";
  return u.str();
}

}  // namespace kitchenmap
