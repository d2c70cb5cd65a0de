#include "semantic_map/plan.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <vector>

#include <Eigen/Geometry>
#include <zlib.h>

#include "semantic_map/detail/furniture_geometry.h"

namespace kitchenmap {
namespace {

using Colour = std::array<std::uint8_t, 3>;
constexpr Colour kTable{243, 227, 195}, kTableEdge{138, 109, 59}, kShelf{232, 224, 240}, kShelfEdge{107, 91, 149};
constexpr Colour kObstacle{200, 200, 200}, kObstacleEdge{90, 90, 90};
constexpr Colour kDoor{214, 39, 40}, kDrawer{31, 119, 180}, kOpening{119, 119, 119}, kObject{44, 160, 44}, kPath{148, 103, 189},
                 kInk{0, 0, 0};

// What the plan is drawn on, in world metres seen from above.
class PlanCanvas {
 public:
  virtual ~PlanCanvas() = default;
  virtual void polygon(const std::vector<Eigen::Vector3d>& points, Colour fill, Colour edge) = 0;
  virtual void line(const Eigen::Vector3d& a, const Eigen::Vector3d& b, Colour colour, double width, bool dashed) = 0;
  virtual void path(const std::vector<Eigen::Vector3d>& points, Colour colour) = 0;
  virtual void dot(const Eigen::Vector3d& at, Colour colour) = 0;
  virtual void text(const Eigen::Vector3d& at, const std::string& words) = 0;
};

// World metres to pixels (y up in the world is up on the page).
struct PixelFrame {
  Eigen::Vector2d lo;
  double top = 0, scale = 100;
  double x(const Eigen::Vector3d& p) const { return (p.x() - lo.x()) * scale; }
  double y(const Eigen::Vector3d& p) const { return (top - p.y()) * scale; }
};

std::string hex(Colour c) {
  char s[8];
  std::snprintf(s, sizeof s, "#%02x%02x%02x", c[0], c[1], c[2]);
  return s;
}

class SvgCanvas : public PlanCanvas {
 public:
  explicit SvgCanvas(PixelFrame f) : f_(f) {}
  void polygon(const std::vector<Eigen::Vector3d>& points, Colour fill, Colour edge) override {
    out_ << "<polygon points=\"" << list(points) << "\" fill=\"" << hex(fill) << "\" stroke=\"" << hex(edge) << "\"/>\n";
  }
  void line(const Eigen::Vector3d& a, const Eigen::Vector3d& b, Colour colour, double width, bool dashed) override {
    out_ << "<line x1=\"" << f_.x(a) << "\" y1=\"" << f_.y(a) << "\" x2=\"" << f_.x(b) << "\" y2=\"" << f_.y(b) << "\" stroke=\""
         << hex(colour) << "\" stroke-width=\"" << width << "\"" << (dashed ? " stroke-dasharray=\"4 3\"" : "") << "/>\n";
  }
  void path(const std::vector<Eigen::Vector3d>& points, Colour colour) override {
    out_ << "<polyline fill=\"none\" stroke=\"" << hex(colour) << "\" stroke-width=\"2\" points=\"" << list(points) << "\"/>\n";
  }
  void dot(const Eigen::Vector3d& at, Colour colour) override {
    out_ << "<circle cx=\"" << f_.x(at) << "\" cy=\"" << f_.y(at) << "\" r=\"5\" fill=\"" << hex(colour) << "\"/>\n";
  }
  void text(const Eigen::Vector3d& at, const std::string& words) override {
    out_ << "<text x=\"" << f_.x(at) << "\" y=\"" << f_.y(at) << "\" dx=\"6\">" << words << "</text>\n";
  }
  std::string str() const { return out_.str(); }

 private:
  std::string list(const std::vector<Eigen::Vector3d>& points) const {
    std::ostringstream s;
    for (const auto& p : points) s << f_.x(p) << ',' << f_.y(p) << ' ';
    return s.str();
  }
  PixelFrame f_;
  std::ostringstream out_;
};

// A 5 x 7 pixel font: digits, upper-case letters and a few signs, each row's 5 bits left to right.
const std::array<std::uint8_t, 7>* glyph(char c) {
  static const std::string chars = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZ-:.=/";
  static const std::array<std::uint8_t, 7> glyphs[] = {
      {14, 17, 19, 21, 25, 17, 14}, {4, 12, 4, 4, 4, 4, 14},     {14, 17, 1, 2, 4, 8, 31},    {31, 2, 4, 2, 1, 17, 14},
      {2, 6, 10, 18, 31, 2, 2},     {31, 16, 30, 1, 1, 17, 14},  {6, 8, 16, 30, 17, 17, 14},  {31, 1, 2, 4, 8, 8, 8},
      {14, 17, 17, 14, 17, 17, 14}, {14, 17, 17, 15, 1, 2, 12},  {14, 17, 17, 31, 17, 17, 17}, {30, 17, 17, 30, 17, 17, 30},
      {14, 17, 16, 16, 16, 17, 14}, {28, 18, 17, 17, 17, 18, 28}, {31, 16, 16, 30, 16, 16, 31}, {31, 16, 16, 30, 16, 16, 16},
      {14, 17, 16, 23, 17, 17, 15}, {17, 17, 17, 31, 17, 17, 17}, {14, 4, 4, 4, 4, 4, 14},     {7, 2, 2, 2, 2, 18, 12},
      {17, 18, 20, 24, 20, 18, 17}, {16, 16, 16, 16, 16, 16, 31}, {17, 27, 21, 21, 17, 17, 17}, {17, 17, 25, 21, 19, 17, 17},
      {14, 17, 17, 17, 17, 17, 14}, {30, 17, 17, 30, 16, 16, 16}, {14, 17, 17, 17, 21, 18, 13}, {30, 17, 17, 30, 20, 18, 17},
      {15, 16, 16, 14, 1, 1, 30},   {31, 4, 4, 4, 4, 4, 4},      {17, 17, 17, 17, 17, 17, 14}, {17, 17, 17, 17, 17, 10, 4},
      {17, 17, 17, 21, 21, 21, 10}, {17, 17, 10, 4, 10, 17, 17}, {17, 17, 10, 4, 4, 4, 4},     {31, 1, 2, 4, 8, 16, 31},
      {0, 0, 0, 31, 0, 0, 0},       {0, 12, 12, 0, 12, 12, 0},   {0, 0, 0, 0, 0, 12, 12},     {0, 0, 31, 0, 31, 0, 0},
      {1, 1, 2, 4, 8, 16, 16}};
  const std::size_t k = chars.find(char(std::toupper(static_cast<unsigned char>(c))));
  return k == std::string::npos ? nullptr : &glyphs[k];
}

class RasterCanvas : public PlanCanvas {
 public:
  RasterCanvas(PixelFrame f, int width, int height)
      : f_(f), width_(width), height_(height), pixels_(std::size_t(width) * std::size_t(height), Colour{255, 255, 255}) {}

  void polygon(const std::vector<Eigen::Vector3d>& points, Colour fill, Colour edge) override {
    // Scan lines: a pixel is inside when a ray to its right crosses the outline an odd number of times.
    for (int y = 0; y < height_; ++y) {
      std::vector<double> crossings;
      for (std::size_t k = 0; k < points.size(); ++k) {
        const Eigen::Vector3d& a = points[k];
        const Eigen::Vector3d& b = points[(k + 1) % points.size()];
        const double ya = f_.y(a), yb = f_.y(b), yc = y + 0.5;
        if ((ya <= yc) != (yb <= yc)) crossings.push_back(f_.x(a) + (yc - ya) / (yb - ya) * (f_.x(b) - f_.x(a)));
      }
      std::sort(crossings.begin(), crossings.end());
      for (std::size_t k = 0; k + 1 < crossings.size(); k += 2)
        for (int x = int(std::ceil(crossings[k] - 0.5)); x <= int(std::floor(crossings[k + 1] - 0.5)); ++x) set(x, y, fill);
    }
    for (std::size_t k = 0; k < points.size(); ++k) line(points[k], points[(k + 1) % points.size()], edge, 1, false);
  }
  void line(const Eigen::Vector3d& a, const Eigen::Vector3d& b, Colour colour, double width, bool dashed) override {
    const Eigen::Vector2d p(f_.x(a), f_.y(a)), q(f_.x(b), f_.y(b));
    const int steps = std::max(1, int(std::ceil((q - p).norm())));
    for (int k = 0; k <= steps; ++k) {
      if (dashed && (k / 4) % 2 == 1) continue;
      const Eigen::Vector2d c = p + (q - p) * (double(k) / steps);
      disc(c, width / 2, colour);
    }
  }
  void path(const std::vector<Eigen::Vector3d>& points, Colour colour) override {
    for (std::size_t k = 1; k < points.size(); ++k) line(points[k - 1], points[k], colour, 2, false);
  }
  void dot(const Eigen::Vector3d& at, Colour colour) override { disc({f_.x(at), f_.y(at)}, 5, colour); }
  void text(const Eigen::Vector3d& at, const std::string& words) override {
    int x = int(f_.x(at)) + 6;
    const int y = int(f_.y(at)) - 7;
    for (char c : words) {
      if (const auto* g = glyph(c))
        for (int row = 0; row < 7; ++row)
          for (int col = 0; col < 5; ++col)
            if ((*g)[row] & (16 >> col)) set(x + col, y + row, kInk);
      x += 6;
    }
  }

  // PNG: signature, IHDR, one zlib-compressed IDAT of filter-0 rows, IEND.
  std::string png() const {
    std::string raw;
    for (int y = 0; y < height_; ++y) {
      raw.push_back('\0');
      for (int x = 0; x < width_; ++x) raw.append(reinterpret_cast<const char*>(pixels_[std::size_t(y) * width_ + x].data()), 3);
    }
    uLongf size = compressBound(uLong(raw.size()));
    std::string compressed(size, '\0');
    compress2(reinterpret_cast<Bytef*>(&compressed[0]), &size, reinterpret_cast<const Bytef*>(raw.data()), uLong(raw.size()), 6);
    compressed.resize(size);
    std::string header;
    for (std::uint32_t v : {std::uint32_t(width_), std::uint32_t(height_)}) header += be32(v);
    header += std::string{8, 2, 0, 0, 0};  // 8-bit RGB, no interlace
    return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", header) + chunk("IDAT", compressed) + chunk("IEND", "");
  }

 private:
  static std::string be32(std::uint32_t v) {
    return {char(v >> 24), char((v >> 16) & 255), char((v >> 8) & 255), char(v & 255)};
  }
  static std::string chunk(const std::string& type, const std::string& data) {
    const std::string body = type + data;
    const uLong crc = crc32(0L, reinterpret_cast<const Bytef*>(body.data()), uInt(body.size()));
    return be32(std::uint32_t(data.size())) + body + be32(std::uint32_t(crc));
  }
  void set(int x, int y, Colour c) {
    if (x >= 0 && y >= 0 && x < width_ && y < height_) pixels_[std::size_t(y) * width_ + x] = c;
  }
  void disc(const Eigen::Vector2d& c, double radius, Colour colour) {
    const int r = int(std::ceil(radius));
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx)
        if (dx * dx + dy * dy <= radius * radius + 0.5) set(int(c.x()) + dx, int(c.y()) + dy, colour);
  }

  PixelFrame f_;
  int width_, height_;
  std::vector<Colour> pixels_;
};

std::vector<Eigen::Vector3d> points(const nlohmann::json& list) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : list) out.push_back(vectorFromJson(p));
  return out;
}

// Where a front opens to, seen from above: a drawer's pull, a door's free edge swung out.
std::pair<Eigen::Vector3d, Eigen::Vector3d> openingOf(const nlohmann::json& f, const detail::FrontGeometry& g) {
  const auto a = f.value("articulation", nlohmann::json::object());
  if (a.value("type", "") != "revolute") return {g.centre, g.centre + 0.25 * g.n};
  const Eigen::Vector3d hinge = vectorFromJson(a.at("origin"));
  const Eigen::Vector3d free_edge = (hinge - g.corners[0]).norm() < (hinge - g.corners[1]).norm() ? g.corners[1] : g.corners[0];
  return {hinge, hinge + (free_edge - hinge).norm() * g.n};
}

// The pixel frame around everything the plan shows, with half a metre of margin.
PixelFrame frameOf(const nlohmann::json& map, double scale, Eigen::Vector2d& size) {
  Eigen::AlignedBox2d box;
  const auto add = [&](const Eigen::Vector3d& p) { box.extend(p.head<2>()); };
  for (const auto& f : map.at("furniture")) {
    for (const auto& p : points(f.value("polygon", nlohmann::json::array()))) add(p);
    if (f.contains("front"))
      for (const auto& c : points(f["front"]["corners"])) add(c);
    if (f.value("class", "") == "obstacle")
      for (const auto& c : detail::ObstacleBox(f).footprint()) add(c);
  }
  for (const auto& o : map.value("objects", nlohmann::json::array())) add(vectorFromJson(o.at("centroid")));
  for (const auto& s : map.value("scans", nlohmann::json::array())) add(vectorFromJson(s.at("pose").at("translation")));
  if (box.isEmpty()) box.extend(Eigen::Vector2d(0, 0));
  box.extend(box.min() - Eigen::Vector2d::Constant(0.5)), box.extend(box.max() + Eigen::Vector2d::Constant(0.5));
  size = box.sizes() * scale;
  return {box.min(), box.max().y(), scale};
}

void drawPlan(const nlohmann::json& map, PlanCanvas& c) {
  for (const auto& f : map.at("furniture")) {  // obstacles first: what stands on them or in front stays visible
    if (f.value("class", "") != "obstacle") continue;
    const std::vector<Eigen::Vector3d> footprint = detail::ObstacleBox(f).footprint();
    c.polygon(footprint, kObstacle, kObstacleEdge);
    c.text(footprint[0], "obstacle " + f.at("id").get<std::string>());
  }
  for (const auto& f : map.at("furniture")) {
    const std::string cls = f.value("class", ""), id = f.at("id").get<std::string>();
    if (f.contains("polygon")) {
      const bool shelf = cls == "shelf";
      c.polygon(points(f["polygon"]), shelf ? kShelf : kTable, shelf ? kShelfEdge : kTableEdge);
      c.text(vectorFromJson(f["polygon"][0]), f.value("kind", cls) + " " + id);
    }
    if (!f.contains("front")) continue;
    const detail::FrontGeometry g(f);
    const bool drawer = cls == "drawer";
    c.line(g.corners[0], g.corners[1], drawer ? kDrawer : kDoor, 4, false);
    const auto [from, to] = openingOf(f, g);
    c.line(from, to, kOpening, 1, true);
    c.text(to, (drawer ? "drawer " : "door ") + id);
  }
  for (const auto& o : map.value("objects", nlohmann::json::array())) {
    c.dot(vectorFromJson(o.at("centroid")), kObject);
    c.text(vectorFromJson(o.at("centroid")), o.value("class", "unknown"));
  }
  std::vector<Eigen::Vector3d> sensor;
  for (const auto& s : map.value("scans", nlohmann::json::array())) sensor.push_back(vectorFromJson(s.at("pose").at("translation")));
  c.path(sensor, kPath);
}

constexpr double kPixelsPerMetre = 150;
constexpr const char* kLegend = "kitchenmap plan from above: red doors, blue drawers (dashed: how they open), grey obstacles, green objects, purple sensor path";

}  // namespace

std::string planSvg(const nlohmann::json& map) {
  Eigen::Vector2d size;
  const PixelFrame frame = frameOf(map, kPixelsPerMetre, size);
  SvgCanvas c(frame);
  drawPlan(map, c);
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << size.x() << "\" height=\"" << size.y()
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << c.str() << "<text x=\"10\" y=\"20\">" << kLegend << "; 1 m = " << kPixelsPerMetre << " px</text>\n</svg>\n";
  return svg.str();
}

std::string planPng(const nlohmann::json& map) {
  Eigen::Vector2d size;
  const PixelFrame frame = frameOf(map, kPixelsPerMetre, size);
  RasterCanvas c(frame, int(std::ceil(size.x())), int(std::ceil(size.y())));
  drawPlan(map, c);
  c.text({frame.lo.x(), frame.top - 12 / kPixelsPerMetre, 0}, "1 M = 150 PX. RED DOORS, BLUE DRAWERS, GREY OBSTACLES, GREEN OBJECTS, PURPLE SENSOR PATH");
  return c.png();
}

}  // namespace kitchenmap
