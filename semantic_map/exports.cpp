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

namespace kitchenmap {
namespace {

std::string xyz(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << v.x() << ' ' << v.y() << ' ' << v.z();
  return s.str();
}

bool isFront(const nlohmann::json& f) { return f.contains("front"); }

// A front's frame: centre, width and height directions, outward normal.
struct FrontGeometry {
  Eigen::Vector3d corners[4], centre, x, z, n;
  double width = 0, height = 0;
  explicit FrontGeometry(const nlohmann::json& f) {
    for (int k = 0; k < 4; ++k) corners[k] = vectorFromJson(f["front"]["corners"][k]);
    centre = (corners[0] + corners[2]) / 2;
    width = (corners[1] - corners[0]).norm(), height = (corners[3] - corners[0]).norm();
    x = (corners[1] - corners[0]).normalized(), z = (corners[3] - corners[0]).normalized(), n = vectorFromJson(f["front"]["normal"]);
  }
  // Roll-pitch-yaw of the frame whose axes are x, -n, z (URDF's fixed-axis rpy).
  Eigen::Vector3d rpy() const {
    Eigen::Matrix3d r;
    r.col(0) = x, r.col(1) = -n, r.col(2) = z;
    const Eigen::Vector3d ypr = r.eulerAngles(2, 1, 0);
    return {ypr[2], ypr[1], ypr[0]};
  }
};

// A link whose box of `size` sits at `offset` from the link's origin, turned by `rpy`.
void linkWithBox(std::ostringstream& u, const std::string& name, const Eigen::Vector3d& size,
                 const Eigen::Vector3d& offset = Eigen::Vector3d::Zero(), const Eigen::Vector3d& rpy = Eigen::Vector3d::Zero()) {
  const std::string origin = "<origin xyz=\"" + xyz(offset) + "\" rpy=\"" + xyz(rpy) + "\"/>";
  const std::string geometry = "<geometry><box size=\"" + xyz(size) + "\"/></geometry>";
  u << "  <link name=\"" << name << "\">\n    <visual>" << origin << geometry << "</visual>\n    <collision>" << origin << geometry
    << "</collision>\n  </link>\n";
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
      u << "  <joint name=\"" << id << "_fixed\" type=\"fixed\"><parent link=\"world\"/><child link=\"" << id
        << "\"/><origin xyz=\"" << xyz(at) << "\"/></joint>\n";
    }
    if (!isFront(f) || !f.contains("articulation")) continue;
    const FrontGeometry g(f);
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

namespace {

// Top-down drawing: world metres to SVG pixels (y up on the page means +y in the world).
class PlanCanvas {
 public:
  PlanCanvas(const Eigen::AlignedBox2d& box, double scale) : lo_(box.min()), top_(box.max().y()), scale_(scale) {}
  double x(const Eigen::Vector3d& p) const { return (p.x() - lo_.x()) * scale_; }
  double y(const Eigen::Vector3d& p) const { return (top_ - p.y()) * scale_; }
  void line(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const std::string& style) {
    out_ << "<line x1=\"" << x(a) << "\" y1=\"" << y(a) << "\" x2=\"" << x(b) << "\" y2=\"" << y(b) << "\" " << style << "/>\n";
  }
  void polygon(const nlohmann::json& points, const std::string& style, const char* tag = "polygon") {
    out_ << "<" << tag << " points=\"";
    for (const auto& p : points) out_ << x(vectorFromJson(p)) << ',' << y(vectorFromJson(p)) << ' ';
    out_ << "\" " << style << "/>\n";
  }
  void text(const Eigen::Vector3d& at, const std::string& words) {
    out_ << "<text x=\"" << x(at) << "\" y=\"" << y(at) << "\" dx=\"6\">" << words << "</text>\n";
  }
  void dot(const Eigen::Vector3d& at, const std::string& colour) {
    out_ << "<circle cx=\"" << x(at) << "\" cy=\"" << y(at) << "\" r=\"5\" fill=\"" << colour << "\"/>\n";
  }
  std::string str() const { return out_.str(); }

 private:
  Eigen::Vector2d lo_;
  double top_, scale_;
  std::ostringstream out_;
};

// Where a front opens to, seen from above: a drawer's pull, a door's free edge swung out.
std::pair<Eigen::Vector3d, Eigen::Vector3d> openingOf(const nlohmann::json& f, const FrontGeometry& g) {
  const auto a = f.value("articulation", nlohmann::json::object());
  if (a.value("type", "") != "revolute") return {g.centre, g.centre + 0.25 * g.n};
  const Eigen::Vector3d hinge = vectorFromJson(a.at("origin"));
  const Eigen::Vector3d free_edge = (hinge - g.corners[0]).norm() < (hinge - g.corners[1]).norm() ? g.corners[1] : g.corners[0];
  return {hinge, hinge + (free_edge - hinge).norm() * g.n};
}

}  // namespace

std::string planSvg(const nlohmann::json& map) {
  Eigen::AlignedBox2d box;
  const auto add = [&](const Eigen::Vector3d& p) { box.extend(p.head<2>()); };
  for (const auto& f : map.at("furniture")) {
    for (const auto& p : f.value("polygon", nlohmann::json::array())) add(vectorFromJson(p));
    if (isFront(f))
      for (const auto& c : f["front"]["corners"]) add(vectorFromJson(c));
  }
  for (const auto& o : map.value("objects", nlohmann::json::array())) add(vectorFromJson(o.at("centroid")));
  for (const auto& s : map.value("scans", nlohmann::json::array())) add(vectorFromJson(s.at("pose").at("translation")));
  if (box.isEmpty()) box.extend(Eigen::Vector2d(0, 0));
  box.extend(box.min() - Eigen::Vector2d::Constant(0.5)), box.extend(box.max() + Eigen::Vector2d::Constant(0.5));
  const double scale = 150;  // pixels per metre
  PlanCanvas c(box, scale);
  for (const auto& f : map.at("furniture")) {
    const std::string cls = f.value("class", ""), id = f.at("id").get<std::string>();
    if (f.contains("polygon")) {
      c.polygon(f["polygon"], cls == "shelf" ? "fill=\"#e8e0f0\" stroke=\"#6b5b95\"" : "fill=\"#f3e3c3\" stroke=\"#8a6d3b\"");
      c.text(vectorFromJson(f["polygon"][0]), f.value("kind", cls) + " " + id);
    }
    if (!isFront(f)) continue;
    const FrontGeometry g(f);
    const bool drawer = cls == "drawer";
    c.line(g.corners[0], g.corners[1], drawer ? "stroke=\"#1f77b4\" stroke-width=\"4\"" : "stroke=\"#d62728\" stroke-width=\"4\"");
    const auto [from, to] = openingOf(f, g);
    c.line(from, to, "stroke=\"#777\" stroke-dasharray=\"4 3\"");
    c.text(to, (drawer ? "drawer " : "door ") + id);
  }
  for (const auto& o : map.value("objects", nlohmann::json::array())) {
    c.dot(vectorFromJson(o.at("centroid")), "#2ca02c");
    c.text(vectorFromJson(o.at("centroid")), o.value("class", "unknown"));
  }
  nlohmann::json path = nlohmann::json::array();
  for (const auto& s : map.value("scans", nlohmann::json::array())) path.push_back(s.at("pose").at("translation"));
  c.polygon(path, "fill=\"none\" stroke=\"#9467bd\" stroke-width=\"2\"", "polyline");
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << box.sizes().x() * scale << "\" height=\"" << box.sizes().y() * scale
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << c.str() << "<text x=\"10\" y=\"20\">kitchenmap plan, seen from above: red doors, blue drawers (dashed: how they "
      << "open), green objects, purple sensor path; 1 m = " << scale << " px</text>\n</svg>\n";
  return svg.str();
}

}  // namespace kitchenmap
