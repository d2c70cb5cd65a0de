#include "simulation/kitchen.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/random.h"
#include "simulation/detail/draws.h"
#include "simulation/kitchenware.h"
#include "simulation/mesh_io.h"

namespace kitchenmap::sim {
namespace {

constexpr double kRoomDepth = 4.0;      // y extent; the back wall is at y = kRoomDepth
constexpr double kCarcassDepth = 0.58;
constexpr double kFrontThickness = 0.019;
constexpr double kPlinth = 0.10;
constexpr double kPanelThickness = 0.018;  // carcass sides, top, back
constexpr double kCounterBottom = 0.87, kCounterTop = 0.90;
constexpr double kWallCabinetBottom = 1.45, kWallCabinetTop = 2.15, kWallCabinetDepth = 0.35;

using Colour = std::array<std::uint8_t, 3>;

using kitchenmap::detail::between;

Eigen::Isometry3d at(const Eigen::Vector3d& t, double yaw = 0) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.translation() = t;
  return p;
}

class Builder {
 public:
  explicit Builder(const KitchenParams& params) : params_(params), random_(params.seed, 0) {
    // One colour per part type, varied per kitchen, so that colour carries information.
    carcass_ = shade({235, 232, 225});
    front_ = shade({120, 150, 185});
    handle_ = {60, 60, 65};
    wood_ = shade({150, 110, 70});
  }

  Kitchen build() {
    room();
    const double row_end = baseCabinets();
    if (params_.shelf_unit) shelfUnit(row_end + 0.05);
    table();
    for (int c = 0; c < params_.chairs; ++c) chair(c);
    objects();
    return std::move(k_);
  }

 private:
  Colour shade(Colour base) {
    Colour c;
    for (int i = 0; i < 3; ++i) c[i] = std::uint8_t(std::clamp(base[i] + between(random_, -25, 25), 0.0, 255.0));
    return c;
  }

  int part(const std::string& kind, const std::string& name, Colour colour) {
    const int id = int(k_.parts.size());
    k_.parts.push_back({id, kind, name, colour});
    return id;
  }

  // An axis-aligned box from its min and max corners.
  void box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int part_id, double yaw = 0) {
    k_.mesh.append(makeBox(hi - lo), at((lo + hi) / 2, yaw), part_id);
  }

  // A cabinet's carcass, open at the front (y = lo.y) where its fronts close it: two sides, a top,
  // a back, and a solid bottom up to `floor_top` (the plinth of a base unit).
  void carcass(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double floor_top, int part_id) {
    const double t = kPanelThickness;
    box(lo, {lo.x() + t, hi.y(), hi.z()}, part_id);
    box({hi.x() - t, lo.y(), lo.z()}, hi, part_id);
    box({lo.x() + t, lo.y(), hi.z() - t}, {hi.x() - t, hi.y(), hi.z()}, part_id);
    box({lo.x() + t, lo.y(), lo.z()}, {hi.x() - t, hi.y(), floor_top}, part_id);
    box({lo.x() + t, hi.y() - t, floor_top}, {hi.x() - t, hi.y(), hi.z() - t}, part_id);
  }

  void room() {
    row_width_ = 0;
    for (int u = 0; u < params_.base_units; ++u) widths_.push_back(std::array<double, 4>{0.4, 0.5, 0.6, 0.8}[random_.next() % 4]);
    for (double w : widths_) row_width_ += w;
    const double length = row_width_ + 2.2;
    k_.room = Eigen::AlignedBox3d(Eigen::Vector3d(-0.5, 0, 0), Eigen::Vector3d(length, kRoomDepth, 2.6));
    box({-0.5, -0.5, -0.05}, {length, kRoomDepth, 0}, part("floor", "floor", shade({170, 160, 150})));
    const int wall = part("wall", "walls", shade({245, 245, 240}));
    box({-0.5, kRoomDepth, 0}, {length, kRoomDepth + 0.1, 2.6}, wall);
    box({-0.6, -0.5, 0}, {-0.5, kRoomDepth, 2.6}, wall);
    k_.cabinet_front_y = kRoomDepth - kCarcassDepth - kFrontThickness;
  }

  // A front filling the cell [x0, x1] x [z0, z1] less half a gap on every side.
  void front(double x0, double x1, double z0, double z1, const std::string& cls, bool hinge_left, bool wall_unit) {
    const double gap = between(random_, 0.002, 0.004) / 2;
    x0 += gap, x1 -= gap, z0 += gap, z1 -= gap;
    const double y_back = wall_unit ? kRoomDepth - kWallCabinetDepth : kRoomDepth - kCarcassDepth;
    const double y = y_back - kFrontThickness;  // the outer face
    const int index = int(k_.fronts.size());
    Front f;
    f.cls = cls;
    f.part = part("front", "front " + std::to_string(index) + " (" + cls + ")", front_);
    f.corners = {Eigen::Vector3d(x0, y, z0), Eigen::Vector3d(x1, y, z0), Eigen::Vector3d(x1, y, z1), Eigen::Vector3d(x0, y, z1)};
    f.open = std::find(params_.open_fronts.begin(), params_.open_fronts.end(), index) != params_.open_fronts.end();
    f.handle_kind = random_.uniform() < 0.7 ? "bar" : "knob";
    articulate(f, hinge_left, wall_unit, y_back);
    const int handle_part = part("handle", "handle of front " + std::to_string(index), handle_);
    const TriangleMesh moving = movingPart(f, handle_part, y_back);
    k_.mesh.append(moving, openMotion(f), -1);
    // append() gave every face part -1; restore the parts of the moving faces.
    std::copy(moving.face_part.begin(), moving.face_part.end(), k_.mesh.face_part.end() - long(moving.size()));
    k_.fronts.push_back(f);
  }

  // How the front moves and where its handle sits: a drawer pulls out along -y with the handle
  // near its top; a door turns about its hinge edge with the handle near the free edge.
  static void articulate(Front& f, bool hinge_left, bool wall_unit, double y_back) {
    const Eigen::Vector3d& lo = f.corners[0];
    const Eigen::Vector3d& hi = f.corners[2];
    const double y = lo.y();
    if (f.cls == "drawer") {
      f.articulation = "prismatic";
      f.axis = -Eigen::Vector3d::UnitY();
      f.limits = {0, 0.45};
      f.handle = Eigen::Vector3d((lo.x() + hi.x()) / 2, y - 0.03, hi.z() - std::min(0.05, (hi.z() - lo.z()) / 3));
      return;
    }
    f.articulation = "revolute";
    // A positive angle about the axis swings the free edge out of the carcass (-y).
    f.axis = Eigen::Vector3d(0, 0, hinge_left ? -1.0 : 1.0);
    f.origin = {hinge_left ? lo.x() : hi.x(), y_back, (lo.z() + hi.z()) / 2};
    f.limits = {0, 1.75};
    f.handle = Eigen::Vector3d(hinge_left ? hi.x() - 0.04 : lo.x() + 0.04, y - 0.03, wall_unit ? lo.z() + 0.08 : hi.z() - 0.12);
  }

  // The parts that move with the front, as built closed: the panel, the handle (a bar on two
  // posts, or a knob) and, for a drawer, its body.
  static TriangleMesh movingPart(const Front& f, int handle_part, double y_back) {
    const Eigen::Vector3d& lo = f.corners[0];
    const Eigen::Vector3d& hi = f.corners[2];
    const double y = lo.y(), w = hi.x() - lo.x(), h = hi.z() - lo.z(), cx = (lo.x() + hi.x()) / 2;
    TriangleMesh moving;
    moving.append(makeBox({w, kFrontThickness, h}), at({cx, y + kFrontThickness / 2, (lo.z() + hi.z()) / 2}), f.part);
    const Eigen::Vector3d handle = *f.handle;
    if (f.handle_kind == "bar") {
      const bool horizontal = f.cls == "drawer";
      const Eigen::Vector3d size = horizontal ? Eigen::Vector3d(0.14, 0.012, 0.012) : Eigen::Vector3d(0.012, 0.012, 0.14);
      moving.append(makeBox(size), at(handle), handle_part);
      for (double s : {-0.055, 0.055}) {
        const Eigen::Vector3d post = handle + (horizontal ? Eigen::Vector3d(s, 0.015, 0) : Eigen::Vector3d(0, 0.015, s));
        moving.append(makeBox({0.01, 0.03, 0.01}), at(post), handle_part);
      }
    } else {
      Eigen::Isometry3d knob = at(Eigen::Vector3d(handle.x(), y, handle.z()));
      knob.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();  // z -> -y
      moving.append(makeCylinder(0.015, 0.03, 12), knob, handle_part);
    }
    if (f.cls == "drawer") {  // the body, seen when the drawer is pulled out
      const double depth = kCarcassDepth - 0.08;
      moving.append(makeBox({w - 0.04, depth, 0.012}), at({cx, y_back + depth / 2, lo.z() + 0.03}), f.part);
      for (double side : {lo.x() + 0.026, hi.x() - 0.026})
        moving.append(makeBox({0.012, depth, h * 0.7}), at({side, y_back + depth / 2, lo.z() + h * 0.38}), f.part);
    }
    return moving;
  }

  // Doors open by 70 degrees about their hinge, drawers by 30 cm.
  static Eigen::Isometry3d openMotion(const Front& f) {
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    if (!f.open) return motion;
    if (f.cls == "drawer") motion.translation() = f.axis * 0.30;
    else motion = Eigen::Translation3d(f.origin) * Eigen::AngleAxisd(70 * M_PI / 180, f.axis) * Eigen::Translation3d(-f.origin);
    return motion;
  }

  void unitFronts(double x0, double x1, double z0, double z1, bool wall_unit) {
    const double w = x1 - x0;
    const int layout = wall_unit ? (w >= 0.8 ? 1 : 0) : int(random_.next() % 4);
    const bool hinge_left = random_.uniform() < 0.5;
    if (layout == 0 || (layout == 1 && w < 0.8)) {
      front(x0, x1, z0, z1, "cabinet", hinge_left, wall_unit);
    } else if (layout == 1) {
      front(x0, (x0 + x1) / 2, z0, z1, "cabinet", true, wall_unit);
      front((x0 + x1) / 2, x1, z0, z1, "cabinet", false, wall_unit);
    } else if (layout == 2) {  // three drawers, shallow on top
      const double h = z1 - z0;
      const double a = z1 - 0.2 * h, b = a - 0.35 * h;
      front(x0, x1, a, z1, "drawer", false, false);
      front(x0, x1, b, a, "drawer", false, false);
      front(x0, x1, z0, b, "drawer", false, false);
    } else {  // a drawer over a door
      const double split = z1 - between(random_, 0.14, 0.2);
      front(x0, x1, split, z1, "drawer", false, false);
      front(x0, x1, z0, split, "cabinet", hinge_left, false);
    }
  }

  double baseCabinets() {
    const int carcass_part = part("carcass", "base cabinets", carcass_);
    const double x_start = 0.0;
    double x = x_start;
    for (double w : widths_) {
      carcass({x, kRoomDepth - kCarcassDepth, 0}, {x + w, kRoomDepth, kCounterBottom}, kPlinth, carcass_part);
      unitFronts(x, x + w, kPlinth, kCounterBottom - 0.01, false);
      x += w;
    }
    const int counter = part("counter", "counter top", wood_);
    box({x_start, kRoomDepth - kCarcassDepth - 0.04, kCounterBottom}, {x, kRoomDepth, kCounterTop}, counter);
    const double y0 = kRoomDepth - kCarcassDepth - 0.04;
    k_.surfaces.push_back({counter, "table", "counter", kCounterTop,
                           {{x_start, y0, kCounterTop}, {x, y0, kCounterTop}, {x, kRoomDepth, kCounterTop}, {x_start, kRoomDepth, kCounterTop}}});
    if (params_.wall_cabinets) {
      const int upper = part("carcass", "wall cabinets", carcass_);
      double xw = x_start;
      for (double w : widths_) {
        carcass({xw, kRoomDepth - kWallCabinetDepth, kWallCabinetBottom}, {xw + w, kRoomDepth, kWallCabinetTop},
                kWallCabinetBottom + kPanelThickness, upper);
        unitFronts(xw, xw + w, kWallCabinetBottom, kWallCabinetTop, true);
        xw += w;
      }
    }
    return x;
  }

  void shelfUnit(double x0) {
    const double w = 0.8, d = 0.4, h = 1.6, t = 0.02;
    const double y1 = kRoomDepth, y0 = y1 - d;
    const int frame = part("carcass", "shelf unit", wood_);
    box({x0, y0, 0}, {x0 + t, y1, h}, frame);
    box({x0 + w - t, y0, 0}, {x0 + w, y1, h}, frame);
    box({x0, y0, h - t}, {x0 + w, y1, h}, frame);
    box({x0, y1 - 0.01, 0}, {x0 + w, y1, h}, frame);  // back panel
    for (double z : {0.05, 0.42, 0.80, 1.18}) {
      const int shelf = part("shelf", "shelf at " + std::to_string(int(z * 100)) + " cm", wood_);
      box({x0 + t, y0, z - t}, {x0 + w - t, y1 - 0.01, z}, shelf);
      k_.surfaces.push_back({shelf, "shelf", "shelf", z,
                             {{x0 + t, y0, z}, {x0 + w - t, y0, z}, {x0 + w - t, y1 - 0.01, z}, {x0 + t, y1 - 0.01, z}}});
    }
  }

  void table() {
    const double height = between(random_, 0.70, 0.78);
    const double w = 1.2, d = 0.8;
    table_centre_ = {row_width_ / 2 + between(random_, -0.3, 0.3), k_.cabinet_front_y - between(random_, 1.3, 1.6)};
    const double x0 = table_centre_.x() - w / 2, y0 = table_centre_.y() - d / 2;
    const int top = part("table", "table", wood_);
    box({x0, y0, height - 0.03}, {x0 + w, y0 + d, height}, top);
    const int legs = part("obstacle", "table legs", wood_);
    for (double lx : {x0 + 0.05, x0 + w - 0.1})
      for (double ly : {y0 + 0.05, y0 + d - 0.1}) box({lx, ly, 0}, {lx + 0.05, ly + 0.05, height - 0.03}, legs);
    k_.surfaces.push_back({top, "table", "table", height,
                           {{x0, y0, height}, {x0 + w, y0, height}, {x0 + w, y0 + d, height}, {x0, y0 + d, height}}});
  }

  void chair(int index) {
    const int id = part("obstacle", "chair " + std::to_string(index), shade({90, 70, 60}));
    const double side = index % 2 ? 1.0 : -1.0;
    const Eigen::Vector2d c = table_centre_ + Eigen::Vector2d(side * 0.85, between(random_, -0.2, 0.2));
    const double s = 0.42;
    box({c.x() - s / 2, c.y() - s / 2, 0.42}, {c.x() + s / 2, c.y() + s / 2, 0.46}, id);
    const double back_x = c.x() + side * (s / 2 - 0.02);
    box({back_x - 0.02, c.y() - s / 2, 0.46}, {back_x + 0.02, c.y() + s / 2, 0.9}, id);
    for (double lx : {c.x() - s / 2, c.x() + s / 2 - 0.04})
      for (double ly : {c.y() - s / 2, c.y() + s / 2 - 0.04}) box({lx, ly, 0}, {lx + 0.04, ly + 0.04, 0.42}, id);
  }

  // A mesh of the class from mesh_dir (any of the formats readMesh reads), if any.
  std::optional<TriangleMesh> meshObject(const std::string& cls) {
    if (params_.mesh_dir.empty()) return std::nullopt;
    const std::filesystem::path dir = std::filesystem::path(params_.mesh_dir) / cls;
    if (!std::filesystem::is_directory(dir)) return std::nullopt;
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (isMeshFile(e.path().string())) files.push_back(e.path().string());
    if (files.empty()) return std::nullopt;
    std::sort(files.begin(), files.end());
    TriangleMesh m = readMeshStanding(files[random_.next() % files.size()]);
    const double scale = between(random_, 0.9, 1.1);
    for (Eigen::Vector3d& v : m.vertices) v *= scale;
    return m;
  }

  void objects() {
    const std::vector<std::string>& classes = defaultClasses();
    const int count = std::clamp(params_.objects, 0, 8);
    std::vector<Eigen::Vector2d> placed;
    for (int i = 0; i < count; ++i) {
      const std::string cls = classes[random_.next() % classes.size()];
      std::optional<TriangleMesh> from_file;
      if (random_.uniform() < 0.5) from_file = meshObject(cls);
      const TriangleMesh shape = from_file ? *from_file : makeKitchenware(cls, random_);
      const bool on_table = i % 2 == 0;
      const Surface& s = on_table ? k_.surfaces[k_.surfaces.size() - 1] : k_.surfaces[0];
      const Eigen::AlignedBox3d sb = [&] { Eigen::AlignedBox3d b; for (const auto& p : s.polygon) b.extend(p); return b; }();
      const double radius = bounds(shape).sizes().head<2>().norm() / 2;
      // A spot on the surface clear of the objects already there (a few tries, else skipped).
      std::optional<Eigen::Vector2d> spot;
      for (int attempt = 0; attempt < 30 && !spot; ++attempt) {
        const double cy = between(random_, sb.min().y() + radius + 0.03, sb.max().y() - radius - 0.12);  // y first,
        const double cx = between(random_, sb.min().x() + radius + 0.03, sb.max().x() - radius - 0.03);  // as made
        const Eigen::Vector2d c(cx, cy);
        bool clear = true;
        for (const Eigen::Vector2d& p : placed) clear = clear && (p - c).norm() > radius + 0.15;
        if (clear) spot = c;
      }
      if (!spot) continue;
      placed.push_back(*spot);
      PlacedObject o;
      o.cls = cls;
      o.part = part("object", "object " + std::to_string(k_.objects.size()) + " (" + cls + ")", shade({200, 60, 50}));
      o.on = s.part;
      o.pose = at({spot->x(), spot->y(), s.height}, between(random_, 0, 2 * M_PI));
      k_.mesh.append(shape, o.pose, o.part);
      for (const Eigen::Vector3d& v : shape.vertices) o.bbox.extend(o.pose * v);
      k_.objects.push_back(o);
    }
  }

  const KitchenParams& params_;
  Random random_;
  Kitchen k_;
  Colour carcass_, front_, handle_, wood_;
  std::vector<double> widths_;
  double row_width_ = 0;
  Eigen::Vector2d table_centre_ = Eigen::Vector2d::Zero();
};

}  // namespace

Kitchen buildKitchen(const KitchenParams& params) { return Builder(params).build(); }

}  // namespace kitchenmap::sim
