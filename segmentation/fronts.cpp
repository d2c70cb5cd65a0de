#include "segmentation/fronts.h"

#include <algorithm>
#include <bitset>
#include <cmath>
#include <iterator>
#include <numeric>

#include <Eigen/Geometry>

#include "core/statistics.h"
#include "segmentation/plane_pieces.h"

namespace kitchenmap {
namespace {

Eigen::Vector3d position(const Cloud& cloud, std::uint32_t i) { return cloud[i].getVector3fMap().cast<double>(); }
Eigen::Vector3d normalOf(const Cloud& cloud, std::uint32_t i) { return cloud[i].getNormalVector3fMap().cast<double>(); }

// The horizontal directions (modulo sign) that many near-horizontal normals share: the normals of
// the walls and front rows, at most `count` of them, each the mean of its peak's normals.
std::vector<Eigen::Vector3d> wallDirections(const Cloud& cloud, const Eigen::Vector3d& up, std::size_t count) {
  const Eigen::Vector3d e1 = up.unitOrthogonal(), e2 = up.cross(e1);
  constexpr int kBins = 36;  // 5 degrees over [0, 180)
  std::vector<double> histogram(kBins, 0);
  std::vector<Eigen::Vector2d> sums(kBins, Eigen::Vector2d::Zero());
  for (std::uint32_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d n = normalOf(cloud, i);
    if (!n.allFinite() || std::abs(n.dot(up)) > std::sin(20 * M_PI / 180)) continue;
    Eigen::Vector2d h(n.dot(e1), n.dot(e2));
    if (h.y() < 0 || (h.y() == 0 && h.x() < 0)) h = -h;
    const double angle = std::atan2(h.y(), h.x());
    const int bin = std::min(kBins - 1, int(angle / M_PI * kBins));
    histogram[bin] += 1;
    sums[bin] += h.normalized();
  }
  const double total = std::accumulate(histogram.begin(), histogram.end(), 0.0);
  std::vector<Eigen::Vector3d> directions;
  std::vector<bool> taken(kBins, false);
  // Each bin's mass with its two neighbours on each side (angles wrap at 180 degrees).
  std::vector<double> mass(kBins, 0);
  for (int b = 0; b < kBins; ++b)
    for (int k = -2; k <= 2; ++k) mass[b] += histogram[(b + k + kBins) % kBins];
  const auto peak = [&](int b) { return mass[b] >= mass[(b + 1) % kBins] && mass[b] >= mass[(b + kBins - 1) % kBins]; };
  while (directions.size() < count) {
    // The densest free bin that is a peak of its own: the tail of a noisy wall's normals beside a
    // direction already taken is none.
    int best = -1;
    double best_mass = 0;
    for (int b = 0; b < kBins; ++b)
      if (!taken[b] && peak(b) && mass[b] > best_mass) best_mass = mass[b], best = b;
    if (best < 0 || best_mass < 0.05 * total) break;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (int k = -2; k <= 2; ++k) {
      const int b = (best + k + kBins) % kBins;
      // Bins across the wrap hold the opposite orientation of the same direction.
      sum += (best + k < 0 || best + k >= kBins) ? Eigen::Vector2d(-sums[b]) : sums[b];
    }
    for (int k = -4; k <= 4; ++k) taken[(best + k + kBins) % kBins] = true;
    const Eigen::Vector2d d = sum.normalized();
    directions.push_back((d.x() * e1 + d.y() * e2).normalized());
  }
  return directions;
}

// A vertical plane read as an image: s to the right (seen from in front), t up, in cells.
struct PlaneImage {
  Eigen::Vector3d normal, right, upward, origin;  // origin: the image's bottom-left corner
  double cell = 0.01, band = 0.015;
  int width = 0, height = 0;
  std::vector<int> on, behind;                     // point counts per cell: on the plane, behind it
  std::vector<int> front_count;                    // points from the band's back up to the handle depth ...
  std::vector<double> front_offset;                // ... and the sum of their offsets from the plane
  std::vector<int> beyond;                         // points from the handle depth out to twice it
  std::vector<std::pair<std::uint32_t, int>> members;  // (model point, cell) of each of those points
  std::vector<std::pair<int, Eigen::Vector3f>> surface_colours;  // (cell, rgb) of each point counted in `on`
  std::vector<std::uint64_t> on_views;             // per cell: the scans behind its points in `on` (when known)

  int index(int s, int t) const { return t * width + s; }
  bool inside(int s, int t) const { return s >= 0 && t >= 0 && s < width && t < height; }
  Eigen::Vector3d at(double s, double t) const { return origin + (s * right + t * upward) * cell; }
};

// The mean offset of a cell's points from the plane (its handle layer included).
double meanOffset(const PlaneImage& im, int c) { return im.front_offset[c] / im.front_count[c]; }

// The normal of a piece turned to where its points' normals face (the sensors' side).
Eigen::Vector3d outwardNormal(const Cloud& cloud, const PlanePiece& piece) {
  Eigen::Vector3d n = piece.plane.head<3>();
  double agree = 0;
  for (std::uint32_t i : piece.points) {
    const Eigen::Vector3d m = normalOf(cloud, i);
    if (m.allFinite()) agree += m.dot(n);
  }
  return agree < 0 ? -n : n;
}

PlaneImage imageOf(const Cloud& cloud, const PlanePiece& piece, const FrontParams& p, const std::vector<std::uint64_t>& views) {
  PlaneImage im;
  im.cell = p.cell;
  im.normal = outwardNormal(cloud, piece);
  const double offset = piece.plane.head<3>().dot(im.normal) * piece.plane[3];
  im.right = p.up.cross(im.normal).normalized();
  im.upward = im.normal.cross(im.right);
  im.band = piece.band;
  Eigen::AlignedBox2d box;
  for (std::uint32_t i : piece.points) {
    const Eigen::Vector3d q = position(cloud, i);
    box.extend(Eigen::Vector2d(im.right.dot(q), im.upward.dot(q)));
  }
  im.origin = -offset * im.normal + (box.min().x() - p.cell) * im.right + (box.min().y() - p.cell) * im.upward;
  im.width = int(std::ceil(box.sizes().x() / p.cell)) + 2;
  im.height = int(std::ceil(box.sizes().y() / p.cell)) + 2;
  const std::size_t cells = std::size_t(im.width) * std::size_t(im.height);
  im.on.assign(cells, 0), im.behind.assign(cells, 0), im.front_count.assign(cells, 0), im.front_offset.assign(cells, 0);
  im.beyond.assign(cells, 0);
  if (!views.empty()) im.on_views.assign(cells, 0);
  for (std::uint32_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d q = position(cloud, i) - im.origin;
    const double off = im.normal.dot(q);
    if (off < -p.gap_depth || off > 2 * p.handle_depth) continue;
    const int s = int(std::floor(im.right.dot(q) / p.cell)), t = int(std::floor(im.upward.dot(q) / p.cell));
    if (!im.inside(s, t)) continue;
    const int c = im.index(s, t);
    if (off > p.handle_depth) {
      ++im.beyond[c];
      continue;
    }
    if (off < -im.band) {
      ++im.behind[c];
      continue;
    }
    ++im.front_count[c];
    im.front_offset[c] += off;
    im.members.push_back({i, c});
    // A point on the plane's surface faces the way the plane does (floor and counter-top points
    // that touch the plane do not).
    const Eigen::Vector3d n = normalOf(cloud, i);
    if (off <= im.band && !(n.allFinite() && std::abs(n.dot(im.normal)) < std::cos(45 * M_PI / 180))) {
      ++im.on[c];
      im.surface_colours.push_back({c, cloud[i].getRGBVector3i().cast<float>()});
      if (!views.empty()) im.on_views[c] |= views[i];
    }
  }
  return im;
}

// Axis-aligned rectangles in image cells: [s0, s1) x [t0, t1).
struct Region {
  double s0 = 0, s1 = 0, t0 = 0, t1 = 0;
  double width() const { return s1 - s0; }
  double height() const { return t1 - t0; }
  bool contains(const Eigen::Vector2d& q) const { return q.x() >= s0 && q.x() < s1 && q.y() >= t0 && q.y() < t1; }
};

struct ImageHandle {
  Region extent;              // in cells
  Eigen::Vector2d centre;     // in cells
  FrontHandle handle;
};

// Connected components of the cells where `flag` holds (8-neighbours).
std::vector<std::vector<int>> components(const PlaneImage& im, const std::vector<bool>& flag) {
  std::vector<bool> seen(flag.size(), false);
  std::vector<std::vector<int>> out;
  for (int c = 0; c < int(flag.size()); ++c) {
    if (!flag[c] || seen[c]) continue;
    std::vector<int> stack = {c}, members;
    seen[c] = true;
    while (!stack.empty()) {
      const int k = stack.back();
      stack.pop_back();
      members.push_back(k);
      const int s = k % im.width, t = k / im.width;
      for (int dt = -1; dt <= 1; ++dt)
        for (int ds = -1; ds <= 1; ++ds) {
          if (!im.inside(s + ds, t + dt)) continue;
          const int n = im.index(s + ds, t + dt);
          if (flag[n] && !seen[n]) seen[n] = true, stack.push_back(n);
        }
    }
    out.push_back(std::move(members));
  }
  return out;
}

// `flag` grown by one cell (8-neighbours).
std::vector<bool> dilated(const PlaneImage& im, const std::vector<bool>& flag) {
  std::vector<bool> out = flag;
  for (int t = 0; t < im.height; ++t)
    for (int s = 0; s < im.width; ++s) {
      if (!flag[im.index(s, t)]) continue;
      for (int dt = -1; dt <= 1; ++dt)
        for (int ds = -1; ds <= 1; ++ds)
          if (im.inside(s + ds, t + dt)) out[im.index(s + ds, t + dt)] = true;
    }
  return out;
}

// Whether a cell holds any point near the plane: on it, behind it or standing out of it.
bool seen(const PlaneImage& im, int c) { return im.front_count[c] + im.behind[c] + im.beyond[c] > 0; }

// Of the cells [s0, s1) x [t0, t1) (inside the image or not), how many hold points on the plane,
// and how many there are (with `seen_only`, of those that hold any point).
std::pair<int, int> cellsOnPlane(const PlaneImage& im, int s0, int s1, int t0, int t1, bool seen_only = false) {
  int on = 0, total = 0;
  for (int t = t0; t < t1; ++t)
    for (int s = s0; s < s1; ++s) {
      const bool inside = im.inside(s, t);
      if (seen_only && !(inside && seen(im, im.index(s, t)))) continue;
      ++total, on += inside && im.on[im.index(s, t)] > 0;
    }
  return {on, total};
}

// The share of the cells in the ring `width` cells wide around `r` that hold points on the plane
// (with `seen_only`, of those that hold any point).
double onShareAround(const PlaneImage& im, const Region& r, int width, bool seen_only = false) {
  const int s0 = int(r.s0), s1 = int(r.s1), t0 = int(r.t0), t1 = int(r.t1);
  const auto [outer_on, outer] = cellsOnPlane(im, s0 - width, s1 + width, t0 - width, t1 + width, seen_only);
  const auto [inner_on, inner] = cellsOnPlane(im, s0, s1, t0, t1, seen_only);
  return outer > inner ? double(outer_on - inner_on) / (outer - inner) : 0;
}

// The least share, over the four sides of `r`, of the cells in the strip `width` cells wide along
// that side that hold points on the plane, of those that hold any point (where the sensors saw
// past a handle, its shadow empties the cells beside it; where sampling is sparse, others are
// empty too). A side with no point at all shows no plane: beside the edge of a panel standing in
// front of the plane, what the panel hides is empty all along.
double onShareOnEachSide(const PlaneImage& im, const Region& r, int width) {
  const int s0 = int(r.s0), s1 = int(r.s1), t0 = int(r.t0), t1 = int(r.t1);
  const std::array<std::array<int, 4>, 4> strips = {{{s0 - width, s0, t0, t1}, {s1, s1 + width, t0, t1},
                                                     {s0, s1, t0 - width, t0}, {s0, s1, t1, t1 + width}}};
  double least = 1;
  for (const auto& [a, b, c, d] : strips) {
    const auto [on, total] = cellsOnPlane(im, a, b, c, d, true);
    least = std::min(least, total ? double(on) / total : 0.0);
  }
  return least;
}

// Per cell, the points from the plane's back up to the handle depth: how many, and the sum of
// their offsets from the plane.
struct OffsetField {
  std::vector<int> count;
  std::vector<double> sum;
  bool holds(int c) const { return count[c] >= 2; }
  double mean(int c) const { return sum[c] / count[c]; }
};

OffsetField cellOffsets(const PlaneImage& im) { return {im.front_count, im.front_offset}; }

// The same pooled over each cell and its 8 neighbours: where the sensors saw the plane from far
// off, a cell holds a point or two whose noise hides a knob that nine cells' points show.
OffsetField pooledOffsets(const PlaneImage& im) {
  OffsetField pooled{std::vector<int>(im.front_count.size(), 0), std::vector<double>(im.front_offset.size(), 0.0)};
  for (int t = 0; t < im.height; ++t)
    for (int s = 0; s < im.width; ++s)
      for (int dt = -1; dt <= 1; ++dt)
        for (int ds = -1; ds <= 1; ++ds) {
          if (!im.inside(s + ds, t + dt)) continue;
          const int from = im.index(s + ds, t + dt), to = im.index(s, t);
          pooled.count[to] += im.front_count[from], pooled.sum[to] += im.front_offset[from];
        }
  return pooled;
}

// The level and spread of a field's mean offsets around each cell (over blocks of cells and
// their neighbours): where the plane is seen from farther off, or fits it a little less well,
// noise alone lifts some cells as far out as a knob stands.
class LocalLevel {
  static constexpr int kBlock = 10;  // cells

 public:
  LocalLevel(const PlaneImage& im, const OffsetField& field)
      : width_(im.width), bw_((im.width + kBlock - 1) / kBlock), bh_((im.height + kBlock - 1) / kBlock) {
    level_.assign(std::size_t(bw_) * bh_, 0.0), spread_.assign(level_.size(), 0.0);
    for (int bt = 0; bt < bh_; ++bt)
      for (int bs = 0; bs < bw_; ++bs) {
        std::vector<double> means;
        for (int t = (bt - 1) * kBlock; t < (bt + 2) * kBlock; ++t)
          for (int s = (bs - 1) * kBlock; s < (bs + 2) * kBlock; ++s)
            if (im.inside(s, t) && field.holds(im.index(s, t))) means.push_back(field.mean(im.index(s, t)));
        if (means.size() < 20) continue;
        const double m = median(means);
        for (double& v : means) v = std::abs(v - m);
        level_[bt * bw_ + bs] = m, spread_[bt * bw_ + bs] = robustSigma(means);
      }
  }
  double level(int c) const { return level_[block(c)]; }
  double spread(int c) const { return spread_[block(c)]; }

 private:
  int block(int c) const { return (c / width_ / kBlock) * bw_ + (c % width_) / kBlock; }
  int width_, bw_, bh_;
  std::vector<double> level_, spread_;
};

// A field's cells that stand out of its local level by `least` and by `spreads` local spreads.
class Proudness {
 public:
  Proudness(const PlaneImage& im, OffsetField field) : field_(std::move(field)), local_(im, field_) {}
  double spread(int c) const { return local_.spread(c); }
  bool standsOut(int c, double least, double spreads) const {
    if (!field_.holds(c)) return false;
    const double out = field_.mean(c) - local_.level(c);
    return out >= least && out >= spreads * local_.spread(c);
  }

 private:
  OffsetField field_;
  LocalLevel local_;
};

// The bounding region of some cells.
Region extentOf(const PlaneImage& im, const std::vector<int>& cells) {
  Region r{1e9, -1e9, 1e9, -1e9};
  for (int c : cells) {
    const int s = c % im.width, t = c / im.width;
    r.s0 = std::min(r.s0, double(s)), r.s1 = std::max(r.s1, double(s + 1));
    r.t0 = std::min(r.t0, double(t)), r.t1 = std::max(r.t1, double(t + 1));
  }
  return r;
}

// Whether two pieces of proud cells are parts of one horizontal bar, which noise or the
// shadows of its posts broke: both wider than tall, on the same rows, a few centimetres apart.
// The handles of two fronts side by side are farther apart (a pair of doors' knobs by twice
// their inset less their width) or differ in shape (a knob beside a bar).
bool piecesOfOneBar(const Region& a, const Region& b, double cell) {
  constexpr double kPieceGap = 0.03;  // metres
  const bool same_rows = std::abs(a.t0 - b.t0) <= 1 && std::abs(a.t1 - b.t1) <= 1;
  const bool flat = a.width() > a.height() && b.width() > b.height();
  return same_rows && flat && std::max(a.s0, b.s0) - std::min(a.s1, b.s1) <= kPieceGap / cell;
}

// The flagged cells of each component of `grown`, with the pieces of one bar joined (`grown`
// already joins pieces up to two empty cells apart). Pieces of fewer than three cells are
// noise's as often as a bar's, and stay apart.
std::vector<std::vector<int>> handleGroups(const PlaneImage& im, const std::vector<bool>& grown, const std::vector<bool>& flag) {
  constexpr std::size_t kLeastPiece = 3;  // cells
  std::vector<std::vector<int>> groups;
  for (std::vector<int> group : components(im, grown)) {
    group.erase(std::remove_if(group.begin(), group.end(), [&](int c) { return !flag[c]; }), group.end());
    if (!group.empty()) groups.push_back(std::move(group));
  }
  std::vector<Region> extents;
  for (const std::vector<int>& group : groups) extents.push_back(extentOf(im, group));
  for (std::size_t i = 0; i < groups.size(); ++i)
    for (std::size_t j = i + 1; j < groups.size(); ++j) {
      if (groups[i].size() < kLeastPiece || groups[j].size() < kLeastPiece) continue;
      if (!piecesOfOneBar(extents[i], extents[j], im.cell)) continue;
      groups[i].insert(groups[i].end(), groups[j].begin(), groups[j].end());
      Region& r = extents[i];
      const Region& q = extents[j];
      r = {std::min(r.s0, q.s0), std::max(r.s1, q.s1), std::min(r.t0, q.t0), std::max(r.t1, q.t1)};
      groups.erase(groups.begin() + long(j));
      extents.erase(extents.begin() + long(j));
      j = i;  // the joined piece may now reach others
    }
  return groups;
}

// Calls `visit(cell)` for each cell of the image in the ring `width` cells wide around `r`.
template <typename Visit>
void forEachCellAround(const PlaneImage& im, const Region& r, int width, Visit visit) {
  for (int t = int(r.t0) - width; t < int(r.t1) + width; ++t)
    for (int s = int(r.s0) - width; s < int(r.s1) + width; ++s)
      if (im.inside(s, t) && !r.contains(Eigen::Vector2d(s + 0.5, t + 0.5))) visit(im.index(s, t));
}

// The points a cell on the plane typically holds in the ring `width` cells wide around `r`: the
// median over the cells holding any (0 for none).
double typicalOnCountAround(const PlaneImage& im, const Region& r, int width) {
  std::vector<int> counts;
  forEachCellAround(im, r, width, [&](int c) {
    if (im.on[c] > 0) counts.push_back(im.on[c]);
  });
  return counts.empty() ? 0.0 : double(median(std::move(counts)));
}

// How many scans saw the plane in the ring `width` cells wide around `r`.
int scansAround(const PlaneImage& im, const Region& r, int width) {
  std::uint64_t seen = 0;
  forEachCellAround(im, r, width, [&](int c) { seen |= im.on_views[c]; });
  return int(std::bitset<64>(seen).count());
}

// How many scans a set of points stands for, each weighed by its share of them (the inverse
// Simpson index: k scans alike give k; one scan, and a few points that other scans' noise put
// beside its own, about 1). `views`: the scans behind each point.
double effectiveScans(const std::vector<std::uint64_t>& views) {
  std::array<double, 64> points_of{};
  for (std::uint64_t v : views)
    for (int k = 0; k < 64; ++k) points_of[std::size_t(k)] += double((v >> k) & 1u);
  double sum = 0, sum_of_squares = 0;
  for (double n : points_of) sum += n, sum_of_squares += n * n;
  return sum_of_squares > 0 ? sum * sum / sum_of_squares : 0;
}

// The points of a group of cells that stand out of the plane by `height`: their sum, how far
// out each stands, and the scans behind each (when `views` are known).
struct StandingPoints {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::vector<double> offsets;
  std::vector<std::uint64_t> views;
};

StandingPoints standingPoints(const PlaneImage& im, const Cloud& cloud, const std::vector<int>& group, double height,
                              const std::vector<std::uint64_t>& views) {
  StandingPoints standing;
  std::vector<bool> in_group(im.on.size(), false);
  for (int c : group) in_group[c] = true;
  for (const auto& [i, c] : im.members) {
    const double offset = im.normal.dot(position(cloud, i) - im.origin);
    if (!in_group[c] || offset <= height) continue;
    standing.sum += position(cloud, i), standing.offsets.push_back(offset);
    if (!views.empty()) standing.views.push_back(views[i]);
  }
  return standing;
}

// Whether the standing points of a group spanning `r` are a handle's face, seen whole: as many as
// the plane's typical cell around it (`typical` points) holds over `min_handle_area` (noise's tail
// stands out in a few points), standing no farther out than `handle_standoff` (their median; what
// stands farther is another panel in front), and, where the scans are known, from most of the
// scans that saw the plane around it (dust, a reflection or something that moved stands in front
// of a front in one scan of several). A group `smaller_than_a_knob` must also stand out in more
// than one scan's worth of points wherever more than one scan saw the plane around: with two
// scans around, one scan's cluster of dust and the other's noise beside it pass for half.
bool showsAHandlesFace(const PlaneImage& im, const Region& r, bool smaller_than_a_knob, const StandingPoints& standing,
                       double typical, const FrontParams& p) {
  constexpr double kMoreThanOneScan = 1.5;
  const double n = double(standing.offsets.size());
  const double least = p.min_handle_area / (im.cell * im.cell) * typical;
  if (n == 0 || n < least || median(standing.offsets) > p.handle_standoff) return false;
  if (standing.views.empty()) return true;
  const int around = scansAround(im, r, 4);
  const double scans = effectiveScans(standing.views);
  if (smaller_than_a_knob && around > 1 && scans < kMoreThanOneScan) return false;
  return scans >= 0.5 * around;
}

// A group's cells at the sampling around it: `dense` where nearly every cell holds the two points
// its own mean needs to count; fewer where sampling is sparse (a wall cabinet seen from below, a
// point or two a cell), in proportion to the chance that a cell holds two points or more
// (Poisson, at the `typical` count around); three at least.
double cellsAtSampling(double dense, double typical) {
  constexpr double kFewestCells = 3;
  const double two_or_more = 1 - std::exp(-typical) * (1 + typical);
  return std::max(kFewestCells, std::ceil(dense * two_or_more - 1e-9));
}

// A knob 3 cm across covers seven cells of 1 cm and shows in five: the cells it half fills fall
// short of a handle's height. A cluster of dust or a reflection, about 1 cm across, shows in
// three or four.
constexpr double kKnobCells = 5;

// The fewest cells a handle's group may have: four of a knob's five at the sampling around, as
// under a camera's noise its cells fall short of its height more often (the scans tell such a
// group from dust: `showsAHandlesFace`). Five where the cells are `noisy` (their noise hides a
// handle's height): there the pooled cells show a handle, over more cells than its own, and
// noise alone lifts a few.
double leastHandleCells(double typical, bool noisy) {
  constexpr double kCellsInNoise = 4;
  return noisy ? kKnobCells : cellsAtSampling(kCellsInNoise, typical);
}

// Whether a handle's core (the region of its proud cells) stands on a front: the plane shows all
// round it, and on each of its four sides (a handle sits inside its front's edges; the edge of a
// panel standing in front of the plane, or a patch of one, shows the plane on three sides at
// most). Both as far as the sampling around it lets cells hold points (`sampled`, the share of
// cells on the plane 10 cells around; sparse on a wall cabinet seen from below), and on each
// side as far as the handle's shadow lets the sensors see the plane. The core, not the group:
// the rim cells around a bar near its front's lower edge reach the edge's ragged row.
bool standsOnAFront(const PlaneImage& im, const Region& core, const Region& group, double sampled) {
  return onShareAround(im, core, 2) >= 0.6 * sampled &&
         onShareOnEachSide(im, core, 2) >= 0.5 * onShareAround(im, group, 10, true);
}

// Handles: compact groups of cells whose points stand out of the plane on average (robust to
// noise wider than the handle's height), surrounded by the plane and away from the image's
// border (a counter's edge or a chair in front is no handle). Out of the local level, a group's
// cells stand `height` and three local spreads; cells within two of those that stand out less,
// down to `rim_height` (by as much less as the spread is wide) and two spreads, belong to it too:
// a knob 3 cm across fills few cells wholly, and the cells it half fills fall short of `height`.
// Where the cells' noise hides a handle's height (three spreads exceed it), or a cell holds one
// point only (too few for its own mean to count), their pooled neighbourhoods are tried too:
// sparse noisy views show a knob only in the pool. (Elsewhere pools only lift the edges of
// panels standing out a little; pools along strips, tried for bars one cell wide, also lift the
// sensor's small clusters of dust in front of a surface.)
std::vector<ImageHandle> findHandles(const PlaneImage& im, const Cloud& cloud, const FrontParams& p,
                                     const std::vector<std::uint64_t>& views) {
  const double height = p.handle_height, rim_height = p.handle_rim_height;
  constexpr double kHandleSolidity = 0.15, kFarShare = 0.2;
  const Proudness cells(im, cellOffsets(im)), pooled(im, pooledOffsets(im));
  const auto noisy = [&](int c) { return 3 * cells.spread(c) > height; };  // the cells' noise hides a handle's height
  const auto standsOut = [&](int c, double least, double spreads, bool rim) {
    const auto at = [&](const Proudness& field) {
      return field.standsOut(c, rim ? std::max(least, height - field.spread(c)) : least, spreads);
    };
    return at(cells) || ((noisy(c) || im.front_count[c] == 1) && at(pooled));
  };
  std::vector<bool> proud(im.on.size(), false), rim(im.on.size(), false);
  for (int c = 0; c < int(proud.size()); ++c) proud[c] = standsOut(c, height, 3, false);
  const std::vector<bool> near_proud = dilated(im, dilated(im, proud));
  for (int c = 0; c < int(rim.size()); ++c) rim[c] = near_proud[c] && standsOut(c, rim_height, 2, true);
  const std::vector<bool> grown = dilated(im, rim);  // a bar seen in pieces (its posts shadow it) is one handle
  std::vector<ImageHandle> handles;
  const double cell = im.cell;
  for (const std::vector<int>& group : handleGroups(im, grown, rim)) {
    const Region r = extentOf(im, group);
    std::vector<int> proud_cells;
    std::copy_if(group.begin(), group.end(), std::back_inserter(proud_cells), [&](int c) { return proud[c]; });
    const Region core = extentOf(im, proud_cells);
    const bool at_border = core.s0 <= 1 || core.t0 <= 1 || core.s1 >= im.width - 1 || core.t1 >= im.height - 1;
    const double typical = typicalOnCountAround(im, r, 4);  // points a cell on the plane around holds
    if (double(group.size()) < leastHandleCells(typical, noisy(group.front())) || at_border || r.width() * cell > 0.5 || r.height() * cell > 0.5)
      continue;
    // A handle is solid: its proud cells fill a good part of its extent, where noise spreads thin.
    const double sampled = onShareAround(im, r, 10);
    if (group.size() < kHandleSolidity * sampled * r.width() * r.height()) continue;
    if (!standsOnAFront(im, core, r, sampled)) continue;
    // And it is small: nothing stands farther out in front of it (as a shelf board or a bottle
    // in front of a wall would).
    int near = 0, far = 0;
    for (int c : group) near += im.front_count[c], far += im.beyond[c];
    if (far > kFarShare * near) continue;
    const StandingPoints standing = standingPoints(im, cloud, group, height, views);
    const bool smaller_than_a_knob = double(group.size()) < cellsAtSampling(kKnobCells, typical);
    if (!showsAHandlesFace(im, r, smaller_than_a_knob, standing, typical, p)) continue;
    ImageHandle h;
    h.extent = r;
    h.centre = Eigen::Vector2d((r.s0 + r.s1) / 2, (r.t0 + r.t1) / 2);
    const double longer = std::max(r.width(), r.height()) * cell, shorter = std::min(r.width(), r.height()) * cell;
    h.handle.kind = longer >= 0.06 && longer >= 2.2 * shorter ? "bar" : "knob";
    h.handle.vertical = h.handle.kind == "bar" && r.height() > r.width();
    h.handle.position = standing.sum / double(standing.offsets.size());  // the mean of its points that stand out
    handles.push_back(h);
  }
  return handles;
}

struct EdgeEvidence {
  std::vector<bool> border, gap, edge;  // per cell; edge = border or gap
  std::vector<int> off_colour;          // per cell: points on the plane unlike the front around them in colour
};

// Image rows [first, last] (t in cells).
struct RowSpan {
  int first = 0, last = -1;
  bool contains(int t) const { return t >= first && t <= last; }
};

// The rows of a piece between those at its top and bottom that lie off the plane as a whole: a
// counter top's edge standing out over the fronts, a recessed plinth below them, which a band
// widened to a camera's noise takes in. Each row's level is the median of the mean offsets of
// its cells on the plane; from each end, the innermost row within 15 of it that lies `step` off
// the piece's level goes, with every row outside it (a row half on the edge and half on the
// front lies between the two levels).
RowSpan rowsOnPlane(const PlaneImage& im, double step) {
  constexpr int kLeastCells = 5, kMostRows = 15;
  std::vector<double> all;
  std::vector<std::optional<double>> row_level(im.height);
  for (int t = 0; t < im.height; ++t) {
    std::vector<double> row;
    for (int s = 0; s < im.width; ++s)
      if (im.on[im.index(s, t)] > 0 && im.front_count[im.index(s, t)] >= 2) row.push_back(meanOffset(im, im.index(s, t)));
    all.insert(all.end(), row.begin(), row.end());
    if (int(row.size()) >= kLeastCells) row_level[t] = median(std::move(row));
  }
  RowSpan span{0, im.height - 1};
  if (all.empty()) return span;
  const double level = median(std::move(all));
  const auto offRow = [&](int t) { return row_level[t] && std::abs(*row_level[t] - level) >= step; };
  int bottom = 0, top = im.height - 1;
  while (bottom < im.height && !row_level[bottom]) ++bottom;
  while (top >= 0 && !row_level[top]) --top;
  for (int t = bottom; t < std::min(top + 1, bottom + kMostRows); ++t)
    if (offRow(t)) span.first = t + 1;
  for (int t = top; t > std::max(span.first - 1, top - kMostRows); --t)
    if (offRow(t)) span.last = t - 1;
  return span;
}

// The handles that lie wholly on the rows of the plane: what stands proud below a counter's edge
// (its underside, a lip) is no handle, and would mark its cells as part of a front.
std::vector<ImageHandle> handlesOnRows(std::vector<ImageHandle> handles, const RowSpan& rows) {
  const auto off = [&](const ImageHandle& h) { return !rows.contains(int(h.extent.t0)) || !rows.contains(int(h.extent.t1) - 1); };
  handles.erase(std::remove_if(handles.begin(), handles.end(), off), handles.end());
  return handles;
}

// Occupied cells: points on the plane or a handle, small holes (most neighbours occupied) closed.
std::vector<bool> occupancy(const PlaneImage& im, const std::vector<ImageHandle>& handles, const RowSpan& rows) {
  std::vector<bool> occupied(im.on.size(), false);
  for (std::size_t c = 0; c < occupied.size(); ++c) occupied[c] = im.on[c] > 0 && rows.contains(int(c) / im.width);
  for (const ImageHandle& h : handles)
    for (int t = int(h.extent.t0); t < int(h.extent.t1); ++t)
      for (int s = int(h.extent.s0); s < int(h.extent.s1); ++s) occupied[im.index(s, t)] = true;
  std::vector<bool> closed = occupied;
  for (int t = 1; t + 1 < im.height; ++t)
    for (int s = 1; s + 1 < im.width; ++s) {
      int around = 0;
      for (int dt = -1; dt <= 1; ++dt)
        for (int ds = -1; ds <= 1; ++ds) around += (ds || dt) && occupied[im.index(s + ds, t + dt)];
      if (around >= 6) closed[im.index(s, t)] = true;
    }
  return closed;
}

// Gap cells: where clearly more points lie behind the plane than elsewhere on it - two at
// least, a good share of the cell's, and more than chance puts there at the share behind the
// plane's occupied cells (noise, mixed returns at handles). In a cell seen sparsely, a point or
// two of noise behind the plane are half its points, and such cells lined up by chance would
// cut fronts.
std::vector<bool> gapCells(const PlaneImage& im, const std::vector<bool>& occupied) {
  constexpr double kChance = 0.01;  // of a cell's count behind the plane
  std::vector<double> ratios;
  long seen_all = 0, behind_all = 0;
  for (std::size_t c = 0; c < occupied.size(); ++c) {
    const int seen = im.on[c] + im.behind[c];
    if (seen >= 2) ratios.push_back(double(im.behind[c]) / double(seen));
    if (occupied[c]) seen_all += seen, behind_all += im.behind[c];
  }
  const double background = ratios.empty() ? 0 : median(ratios);
  std::vector<double> deviations;
  for (double r : ratios) deviations.push_back(std::abs(r - background));
  const double spread = deviations.empty() ? 0 : robustSigma(std::move(deviations));
  const double gap_level = background + std::max(0.25, 4 * spread);
  const double behind_share = seen_all > 0 ? double(behind_all) / double(seen_all) : 0;
  std::vector<bool> gap(occupied.size(), false);
  for (std::size_t c = 0; c < gap.size(); ++c) {
    const int seen = im.on[c] + im.behind[c];
    gap[c] = im.behind[c] >= 2 && double(im.behind[c]) / seen >= gap_level &&
             binomialTail(im.behind[c], seen, behind_share) < kChance;
  }
  return gap;
}

// Per cell with points on the plane, the median colour (channel by channel) of the mean colours
// of the 7 x 7 cells around it: the colour of the front there, which a gap one cell wide or a
// handle's few cells do not move.
std::vector<Eigen::Vector3f> localColours(const PlaneImage& im) {
  std::vector<Eigen::Vector3f> mean(im.on.size(), Eigen::Vector3f::Zero());
  for (const auto& [c, rgb] : im.surface_colours) mean[c] += rgb / float(im.on[c]);
  std::vector<Eigen::Vector3f> local(im.on.size(), Eigen::Vector3f::Zero());
  std::array<std::vector<float>, 3> channels;
  for (int t = 0; t < im.height; ++t)
    for (int s = 0; s < im.width; ++s) {
      if (!im.on[im.index(s, t)]) continue;
      for (auto& v : channels) v.clear();
      for (int dt = -3; dt <= 3; ++dt)
        for (int ds = -3; ds <= 3; ++ds)
          if (im.inside(s + ds, t + dt) && im.on[im.index(s + ds, t + dt)])
            for (int k = 0; k < 3; ++k) channels[k].push_back(mean[im.index(s + ds, t + dt)][k]);
      for (int k = 0; k < 3; ++k) local[im.index(s, t)][k] = median(channels[k]);
    }
  return local;
}

// Per cell, the points on the plane that differ in colour from the front around them: farther
// from the local colour than 30 (of 255) and five spreads of all points' distances (the front's
// texture and the camera's colour noise). Through a gap a few millimetres wide a sensor sees the
// carcass edge or the shadow behind it, which a camera's range noise hides from the depth test.
// Handles and the cells around them (`shadow`) differ by design and count none; a colourless
// cloud has none.
std::vector<int> offColourCounts(const PlaneImage& im, const std::vector<bool>& shadow) {
  constexpr float kLeastDistance = 30;
  const std::vector<Eigen::Vector3f> local = localColours(im);
  std::vector<float> distances;
  distances.reserve(im.surface_colours.size());
  for (const auto& [c, rgb] : im.surface_colours) distances.push_back((rgb - local[c]).norm());
  std::vector<int> counts(im.on.size(), 0);
  if (distances.empty()) return counts;
  const double least = std::max(double(kLeastDistance), 5 * robustSigma(distances));
  for (std::size_t i = 0; i < distances.size(); ++i) {
    const int c = im.surface_colours[i].first;
    counts[c] += !shadow[c] && distances[i] > least;
  }
  return counts;
}

// Edge points: the border of the occupied cells (except around handles, whose shadow is no
// edge) and the gap cells; and the points unlike the front in colour.
EdgeEvidence edgeEvidence(const PlaneImage& im, const std::vector<bool>& occupied, const std::vector<ImageHandle>& handles) {
  EdgeEvidence e;
  e.border.assign(occupied.size(), false);
  e.edge.assign(occupied.size(), false);
  std::vector<bool> shadow(occupied.size(), false);
  for (const ImageHandle& h : handles)
    for (int t = int(h.extent.t0) - 3; t < int(h.extent.t1) + 3; ++t)
      for (int s = int(h.extent.s0) - 3; s < int(h.extent.s1) + 3; ++s)
        if (im.inside(s, t)) shadow[im.index(s, t)] = true;
  e.gap = gapCells(im, occupied);
  e.off_colour = offColourCounts(im, shadow);
  for (int t = 0; t < im.height; ++t)
    for (int s = 0; s < im.width; ++s) {
      const int c = im.index(s, t);
      e.border[c] = !e.gap[c] && occupied[c] && !shadow[c] &&
                    (!im.inside(s - 1, t) || !im.inside(s + 1, t) || !im.inside(s, t - 1) || !im.inside(s, t + 1) ||
                     !occupied[im.index(s - 1, t)] || !occupied[im.index(s + 1, t)] || !occupied[im.index(s, t - 1)] ||
                     !occupied[im.index(s, t + 1)]);
      e.edge[c] = e.gap[c] || e.border[c];
    }
  return e;
}

// WRANSAC segments through the centres (metres of the image) of the flagged cells.
std::vector<Segment2> segmentsOf(const PlaneImage& im, const std::vector<bool>& flag, const LineParams& params) {
  std::vector<Eigen::Vector2d> points;
  for (int t = 0; t < im.height; ++t)
    for (int s = 0; s < im.width; ++s)
      if (flag[im.index(s, t)]) points.emplace_back((s + 0.5) * im.cell, (t + 0.5) * im.cell);
  return fitSegments(points, std::vector<double>(points.size(), 1.0), params);
}

// A line of the image snapped to an axis: its position across (cells) and its support along.
struct AxisLine {
  double position = 0;
  const Line2* line = nullptr;
  double sign = 1;   // +1 when the family's direction points along the axis
  double coverage(double from, double to, double cell) const {
    return sign > 0 ? line->coverage(from * cell, to * cell) : line->coverage(-to * cell, -from * cell);
  }
};

// The lines of the family closest to `axis` (image axis, unit), when within the tolerance.
std::vector<AxisLine> axisLines(const std::vector<LineFamily>& families, const Eigen::Vector2d& axis, double tolerance_deg,
                                double cell) {
  const LineFamily* best = nullptr;
  for (const LineFamily& f : families)
    if (std::abs(f.direction.dot(axis)) >= std::cos(tolerance_deg * M_PI / 180) &&
        (!best || std::abs(f.direction.dot(axis)) > std::abs(best->direction.dot(axis))))
      best = &f;
  std::vector<AxisLine> out;
  if (!best) return out;
  const Eigen::Vector2d normal(-best->direction.y(), best->direction.x());
  const Eigen::Vector2d across(axis.y(), -axis.x());  // the image coordinate a line's position is measured in
  for (const Line2& line : best->lines) {
    const double middle = (line.support.front().first + line.support.back().second) / 2;
    const Eigen::Vector2d at = line.offset * normal + middle * best->direction;
    out.push_back({std::abs(across.dot(at)) / cell, &line, best->direction.dot(axis) > 0 ? 1.0 : -1.0});
  }
  return out;
}

// The share of a side's cells (the cells along its border row or column, one cell either side
// of it) that hold an edge point (or a gap). Sides in order bottom, right, top, left.
double sideSupport(const std::vector<bool>& flag, const PlaneImage& im, double from, double to, double at, bool vertical) {
  int supported = 0, total = 0;
  for (int k = int(std::floor(from)); k < int(std::ceil(to)); ++k) {
    ++total;
    bool hit = false;
    for (int d = -1; d <= 1 && !hit; ++d) {
      const int s = vertical ? int(std::floor(at)) + d : k, t = vertical ? k : int(std::floor(at)) + d;
      hit = im.inside(s, t) && flag[im.index(s, t)];
    }
    supported += hit;
  }
  return total ? double(supported) / total : 0;
}

double fillOf(const std::vector<bool>& occupied, const PlaneImage& im, const Region& r) {
  int on = 0, total = 0;
  for (int t = int(r.t0); t < int(r.t1); ++t)
    for (int s = int(r.s0); s < int(r.s1); ++s) ++total, on += im.inside(s, t) && occupied[im.index(s, t)];
  return total ? double(on) / total : 0;
}

// The share of occupied cells between the lowest and the highest occupied cell of each column of
// r: a front seen only in part (a wall cabinet from below) is filled up to where the sensor's view
// of it ends, not empty above that.
double seenFillOf(const std::vector<bool>& occupied, const PlaneImage& im, const Region& r) {
  int on = 0, spanned = 0;
  for (int s = int(r.s0); s < int(r.s1); ++s) {
    int lowest = -1, highest = -1, here = 0;
    for (int t = int(r.t0); t < int(r.t1); ++t)
      if (im.inside(s, t) && occupied[im.index(s, t)]) {
        if (lowest < 0) lowest = t;
        highest = t, ++here;
      }
    if (lowest >= 0) on += here, spanned += highest - lowest + 1;
  }
  return spanned ? double(on) / spanned : 0;
}

struct Leaf {
  Region region;
  std::vector<const ImageHandle*> handles;
};

// A piece read as a row of columns side by side (the carcasses' widths), each a stack of fronts.
// Where the gaps between fronts are invisible (most of them, to a sensor looking down), the
// handles tell the layout: a drawer carries its handle in the middle of its width, a door near
// its free edge, and a handle never spans two fronts. The columns are chosen by dynamic
// programming over the cut positions: each handle scores how well it fits its column, each cut
// how much gap evidence runs along it.
class Layout {
  static constexpr double kLeastPart = 0.03;      // metres
  static constexpr double kGapBlock = 0.05;       // metres: the blocks of rows a gap is looked for in ...
  static constexpr double kChance = 0.01;         // ... and how rarely chance may show it in as many of them
  static constexpr double kUnexplained = 16;      // cost of a handle that fits neither way (squared tolerances)
  static constexpr double kEmptyColumn = 2;       // cost of a column without a handle
  static constexpr double kCut = 1;               // cost of a cut (fewer fronts, stacked, explain alike) ...
  static constexpr double kEvidence = 6;          // ... less this much times its evidence (share of its length)
  static constexpr double kBalance = 0.5;         // per square metre of a handled column's width: of two
                                                  // layouts the handles explain alike, the more even one

 public:
  Layout(const PlaneImage& im, const std::vector<AxisLine>& horizontal, const std::vector<bool>& occupied,
         const EdgeEvidence& edges, const std::vector<ImageHandle>& handles, const FrontParams& p)
      : im_(im), horizontal_(horizontal), occupied_(occupied), edges_(edges), handles_(handles), p_(p) {}

  std::vector<Leaf> leaves(const Region& r) const {
    std::vector<Leaf> out;
    for (const Region& column : columns(r)) splitStack(column, out);
    return out;
  }

 private:
  std::vector<const ImageHandle*> handlesIn(const Region& r) const {
    std::vector<const ImageHandle*> inside;
    for (const ImageHandle& h : handles_)
      if (r.contains(h.centre)) inside.push_back(&h);
    return inside;
  }

  // Squared tolerances by which a handle misses its place on a front spanning [a, b) in s:
  // the middle (a drawer, or a door with a central handle) or the door's inset from a side
  // edge, in the outer quarter of the width. A vertical bar belongs to a door.
  double handleCost(const ImageHandle& h, double a, double b) const {
    if (h.extent.s0 < a || h.extent.s1 > b) return kUnexplained;
    const double tolerance = p_.handle_tolerance / p_.cell;
    const double inset = std::min(h.centre.x() - a, b - h.centre.x());
    const double edge = (inset - p_.handle_inset / p_.cell) / tolerance;
    double cost = inset <= (b - a) / 4 ? edge * edge : kUnexplained;
    if (!h.handle.vertical) {
      const double middle = (h.centre.x() - (a + b) / 2) / tolerance;
      cost = std::min(cost, middle * middle);
    }
    return std::min(cost, kUnexplained);
  }

  // Whether two handles are at one height, on fronts side by side: their extents overlap in
  // height or miss each other by less than the tolerance (a door's bar ending where the next
  // door's knob begins). Stacked fronts are a front's height apart.
  bool sideBySide(const ImageHandle& x, const ImageHandle& y) const {
    const double apart = std::max(x.extent.t0, y.extent.t0) - std::min(x.extent.t1, y.extent.t1);
    return apart < p_.handle_tolerance / p_.cell;
  }

  // The cost of a column [a, b) over the rows of r; infinite where it cannot be one.
  double columnCost(const Region& r, double a, double b) const {
    const Region column{a, b, r.t0, r.t1};
    const std::vector<const ImageHandle*> inside = handlesIn(column);
    if (inside.empty()) return (b - a) * p_.cell >= kLeastPart ? kEmptyColumn : INFINITY;
    const double width = (b - a) * p_.cell;
    if (width < p_.min_width || width > p_.max_width) return INFINITY;
    double cost = kBalance * width * width;
    for (std::size_t i = 0; i < inside.size(); ++i) {
      cost += handleCost(*inside[i], a, b);
      // Handles side by side at one height are on two fronts, so in two columns.
      for (std::size_t j = 0; j < i; ++j)
        if (sideBySide(*inside[i], *inside[j])) cost += kUnexplained;
    }
    return cost;
  }

  // Of the blocks of rows (kGapBlock tall) over r, how many the two cell columns beside a cut at
  // s hold points in, and how many of those show a gap: a gap cell, or a point unlike the fronts
  // in colour.
  std::pair<int, int> gapBlocks(const Region& r, int s) const {
    const int rows = std::max(1, int(std::lround(kGapBlock / p_.cell)));
    int seen = 0, shown = 0;
    for (int t0 = int(r.t0); t0 < int(r.t1); t0 += rows) {
      int points = 0, gap = 0;
      for (int t = t0; t < std::min(t0 + rows, int(r.t1)); ++t)
        for (int c : {im_.index(s - 1, t), im_.index(s, t)}) points += im_.on[c], gap += edges_.off_colour[c] + int(edges_.gap[c]);
      seen += points > 0, shown += gap > 0;
    }
    return {seen, shown};
  }

  // The evidence for a vertical cut at each s in [r.s0, r.s1] over the rows of r. A gap between
  // fronts shows a point here and there all along its length - behind the plane or unlike the
  // fronts in colour (the carcass edge, a shadow) - where a handle's rim or a stain clusters in
  // one place and noise scatters everywhere. So the evidence at s is the share of the blocks
  // that show a gap there, less the share typical of the region (the median over all s, which
  // scattered noise sets), scaled to what is left up to 1 - where chance at the typical share
  // would rarely show as many; or the share of the cells along s that are gap cells, where more.
  // (A line fitted through sparse gap cells, which the horizontal cuts use, ran the full height
  // of registered rows through scattered noise and drew columns where there were none.)
  std::vector<double> cutEvidence(const Region& r) const {
    const int n = int(r.width());
    std::vector<std::pair<int, int>> blocks(n + 1, {0, 0});
    std::vector<double> shares;
    for (int i = 1; i < n; ++i) {
      blocks[i] = gapBlocks(r, int(r.s0) + i);
      shares.push_back(blocks[i].first ? double(blocks[i].second) / blocks[i].first : 0);
    }
    const double typical = shares.empty() ? 0 : median(shares);
    std::vector<double> evidence(n + 1, 0);
    for (int i = 1; i < n; ++i) {
      const auto [seen, shown] = blocks[i];
      const bool beyond_chance = seen > 0 && typical < 1 && binomialTail(shown, seen, typical) < kChance;
      const double above_typical = beyond_chance ? (double(shown) / seen - typical) / (1 - typical) : 0;
      evidence[i] = std::max(above_typical, sideSupport(edges_.gap, im_, r.t0, r.t1, r.s0 + i, true));
    }
    return evidence;
  }

  std::vector<Region> columns(const Region& r) const {
    const int n = int(r.width());
    if (n <= 0) return {};
    std::vector<double> best(n + 1, INFINITY);
    std::vector<int> from(n + 1, -1);
    std::vector<double> cut(n, 0);
    const std::vector<double> evidence = cutEvidence(r);
    for (int i = 1; i < n; ++i) cut[i] = kCut - kEvidence * evidence[i];
    // The row may begin and end up to a margin inside what was seen: the ends of a row show
    // a panel's edge and mixed returns a centimetre or two beyond the outer fronts. Leaving out
    // the whole margin costs as much as a cut.
    const int margin = std::min(n / 4, int(kLeastPart / p_.cell));
    const auto trimmed = [&](int cells) { return margin ? kCut * cells / margin : 0.0; };
    for (int i = 0; i <= margin; ++i) best[i] = trimmed(i);
    for (int j = 1; j <= n; ++j)
      for (int i = 0; i < j; ++i) {
        if (!std::isfinite(best[i])) continue;
        const double cost = best[i] + (from[i] >= 0 ? cut[i] : 0.0) + columnCost(r, r.s0 + i, r.s0 + j);
        if (cost < best[j]) best[j] = cost, from[j] = i;
      }
    int end = n;
    for (int j = n - margin; j < n; ++j)
      if (best[j] + trimmed(n - j) < best[end]) end = j;
    if (!std::isfinite(best[end])) return {r};
    std::vector<Region> out;
    for (int j = end; from[j] >= 0; j = from[j]) out.push_back({r.s0 + from[j], r.s0 + j, r.t0, r.t1});
    std::reverse(out.begin(), out.end());
    return out;
  }

  // A column cut along its best-supported horizontal lines, then between stacked handles.
  void splitStack(const Region& r, std::vector<Leaf>& leaves) const {
    const std::vector<const ImageHandle*> inside = handlesIn(r);
    Region a, b;
    if (cutAlongLine(r, a, b) || (inside.size() >= 2 && cutBetweenStackedHandles(r, inside, a, b))) {
      splitStack(a, leaves);
      splitStack(b, leaves);
      return;
    }
    leaves.push_back({r, inside});
  }

  // Whether a strip `height` cells tall and filled `fill`, cut off a part filled `rest_fill`, is
  // a sliver: too small to be a front (a plinth, a reveal), and seen at least half as fully as
  // the rest. A strip much emptier than the rest is where the sensor's view of the front ends,
  // raggedly (a wall cabinet seen from below); cut off there, the next line down would cut off
  // the next such strip, and the front would shrink away from its seen top.
  bool isSliver(double height, double fill, double rest_fill) const {
    constexpr double kSeenAsTheRest = 0.5;
    return height * p_.cell < p_.min_height && fill >= kSeenAsTheRest * rest_fill;
  }

  // The best-supported line across the column that cuts off a sliver or has a front's fill of
  // points on both sides (the ragged edge of what the sensor saw is no border).
  bool cutAlongLine(const Region& r, Region& a, Region& b) const {
    const double least = kLeastPart / p_.cell;
    double best = p_.min_side_support;
    bool found = false;
    for (const AxisLine& l : horizontal_) {
      if (l.position < r.t0 + least || l.position > r.t1 - least) continue;
      const double c = l.coverage(r.s0, r.s1, p_.cell);
      Region below = r, above = r;
      below.t1 = above.t0 = l.position;
      const double below_fill = fillOf(occupied_, im_, below), above_fill = fillOf(occupied_, im_, above);
      const bool sliver = below.height() <= above.height() ? isSliver(below.height(), below_fill, above_fill)
                                                           : isSliver(above.height(), above_fill, below_fill);
      const bool filled = below_fill >= p_.min_fill && above_fill >= p_.min_fill;
      if (c > best && (sliver || filled)) best = c, found = true, a = below, b = above;
    }
    return found;
  }

  // Stacked drawers carry their handles alike, in the middle at one distance below their top
  // edge: the top front shows how far, so the cut above a lower drawer's handle lies that far
  // above it. Above a door's handle (off the middle), or where that distance does not fall
  // between the two handles, the cut is midway between them.
  bool cutBetweenStackedHandles(const Region& r, std::vector<const ImageHandle*> inside, Region& a, Region& b) const {
    std::sort(inside.begin(), inside.end(), [](const auto* x, const auto* y) { return x->centre.y() > y->centre.y(); });
    const ImageHandle* upper = inside[0];
    const ImageHandle* lower = inside[1];
    const double below_top = r.t1 - upper->centre.y();
    if (sideBySide(*lower, *upper)) return false;  // the columns should have parted them
    const bool lower_in_middle = std::abs(lower->centre.x() - (r.s0 + r.s1) / 2) * p_.cell <= p_.handle_tolerance;
    double at = lower->centre.y() + below_top;
    if (!lower_in_middle || at <= lower->extent.t1 || at >= upper->extent.t0) at = (lower->extent.t1 + upper->extent.t0) / 2;
    at = std::round(at);
    const double least = p_.min_height / p_.cell;
    if (at - r.t0 < least || r.t1 - at < least) return false;
    a = r, b = r;
    a.t1 = b.t0 = at;
    return true;
  }

  const PlaneImage& im_;
  const std::vector<AxisLine>& horizontal_;  // lines across the piece, positions in t
  const std::vector<bool>& occupied_;
  const EdgeEvidence& edges_;
  const std::vector<ImageHandle>& handles_;
  const FrontParams& p_;
};

std::array<double, 4> sidesSupport(const std::vector<bool>& flag, const PlaneImage& im, const Region& r) {
  return {sideSupport(flag, im, r.s0, r.s1, r.t0, false), sideSupport(flag, im, r.t0, r.t1, r.s1 - 1, true),
          sideSupport(flag, im, r.s0, r.s1, r.t1 - 1, false), sideSupport(flag, im, r.t0, r.t1, r.s0, true)};
}

// Door or drawer from the front's shape and handle: a vertical bar, or a handle near a side
// edge, belongs to a door; a handle in the middle of the width and near the top of a front no
// taller than a deep drawer (0.5 m), or a front wider than tall and low, to a drawer.
std::string classify(const Region& r, const ImageHandle* handle, double cell) {
  const double w = r.width() * cell, h = r.height() * cell;
  if (handle) {
    if (handle->handle.vertical) return "cabinet";
    const double from_side = std::min(handle->centre.x() - r.s0, r.s1 - handle->centre.x()) / r.width();
    if (from_side < 0.25 && w > 0.25) return "cabinet";
    const double below_top = (r.t1 - handle->centre.y()) / r.height();
    if (from_side >= 0.4 && below_top <= 1.0 / 3 && h <= 0.5) return "drawer";
  }
  return w >= 1.1 * h && h <= 0.4 ? "drawer" : "cabinet";
}

// Whether two parts of a cut share a stretch of border.
bool bordering(const Region& a, const Region& b) {
  const double overlap_s = std::min(a.s1, b.s1) - std::max(a.s0, b.s0), overlap_t = std::min(a.t1, b.t1) - std::max(a.t0, b.t0);
  const bool side_by_side = (a.s1 == b.s0 || b.s1 == a.s0) && overlap_t > 0;
  const bool stacked = (a.t1 == b.t0 || b.t1 == a.t0) && overlap_s > 0;
  return side_by_side || stacked;
}

// The bounding region of the occupied cells.
Region occupiedBounds(const std::vector<bool>& occupied, const PlaneImage& im) {
  std::vector<int> cells;
  for (int c = 0; c < int(occupied.size()); ++c)
    if (occupied[c]) cells.push_back(c);
  return extentOf(im, cells);
}

DetectedFront frontOf(const PlaneImage& im, const Leaf& leaf, const std::array<double, 4>& support) {
  DetectedFront f;
  const Region& r = leaf.region;
  f.corners = {im.at(r.s0, r.t0), im.at(r.s1, r.t0), im.at(r.s1, r.t1), im.at(r.s0, r.t1)};
  f.normal = im.normal;
  f.support = (support[0] + support[1] + support[2] + support[3]) / 4;
  if (leaf.handles.size() == 1) f.handle = leaf.handles.front()->handle;
  f.cls = classify(r, leaf.handles.size() == 1 ? leaf.handles.front() : nullptr, im.cell);
  for (const auto& [i, c] : im.members) {
    const Eigen::Vector2d q(c % im.width + 0.5, c / im.width + 0.5);
    if (r.contains(q)) f.points.push_back(i);
  }
  std::sort(f.points.begin(), f.points.end());
  return f;
}

std::vector<DetectedFront> frontsOfPiece(const Cloud& cloud, const PlanePiece& piece, const FrontParams& p,
                                         const std::vector<std::uint64_t>& views) {
  const PlaneImage im = imageOf(cloud, piece, p, views);
  const RowSpan rows = rowsOnPlane(im, p.off_plane_row);
  const std::vector<ImageHandle> handles = handlesOnRows(findHandles(im, cloud, p, views), rows);
  const std::vector<bool> occupied = occupancy(im, handles, rows);
  const EdgeEvidence edges = edgeEvidence(im, occupied, handles);
  // Border and gap points are fitted apart: the sparse gaps would otherwise wait behind the many
  // short segments of a ragged border.
  std::vector<Segment2> segments = segmentsOf(im, edges.border, p.lines);
  const std::vector<Segment2> gap_segments = segmentsOf(im, edges.gap, p.gap_lines);
  segments.insert(segments.end(), gap_segments.begin(), gap_segments.end());
  const std::vector<LineFamily> families = groupIntoLines(segments, p.lines);
  const std::vector<AxisLine> horizontal = axisLines(families, Eigen::Vector2d::UnitX(), p.lines.direction_tolerance_deg, p.cell);
  const std::vector<Leaf> leaves = Layout(im, horizontal, occupied, edges, handles, p).leaves(occupiedBounds(occupied, im));
  const auto sized = [&](const Region& r) {
    return r.width() * p.cell >= p.min_width && r.width() * p.cell <= p.max_width && r.height() * p.cell >= p.min_height &&
           r.height() * p.cell <= p.max_height && seenFillOf(occupied, im, r) >= p.min_fill &&
           fillOf(occupied, im, r) >= p.min_seen_share;
  };
  std::vector<const Leaf*> handled;
  for (const Leaf& leaf : leaves)
    if (leaf.handles.size() == 1 && sized(leaf.region)) handled.push_back(&leaf);
  std::vector<DetectedFront> fronts;
  for (const Leaf& leaf : leaves) {
    if (!sized(leaf.region) || leaf.handles.size() > 1) continue;
    // A part without a handle is a front only when gaps show along two of its sides and it
    // borders a front with a handle (push-to-open fronts in a row of handled ones); else it is a
    // panel. (One side's gap is too easily noise: on camera models it passed walls as fronts.)
    if (leaf.handles.empty()) {
      const std::array<double, 4> gaps = sidesSupport(edges.gap, im, leaf.region);
      const auto gap_sides = std::count_if(gaps.begin(), gaps.end(), [&](double g) { return g >= p.min_side_support; });
      const bool beside = std::any_of(handled.begin(), handled.end(), [&](const Leaf* h) { return bordering(h->region, leaf.region); });
      if (gap_sides < 2 || !beside) continue;
    }
    fronts.push_back(frontOf(im, leaf, sidesSupport(edges.edge, im, leaf.region)));
  }
  return fronts;
}

// How deep the furniture behind a front is: the distance to the nearest parallel plane behind it
// (the wall its carcass stands against) whose outline lies behind the front's centre.
std::optional<double> depthBehind(const DetectedFront& f, const std::vector<PlanePiece>& pieces, double max_depth) {
  const Eigen::Vector3d centre = (f.corners[0] + f.corners[2]) / 2;
  std::optional<double> depth;
  for (const PlanePiece& piece : pieces) {
    const Eigen::Vector3d n = piece.plane.head<3>();
    if (std::abs(n.dot(f.normal)) < std::cos(10 * M_PI / 180)) continue;
    const double behind = std::abs(n.dot(centre) + piece.plane[3]);
    const bool farther = n.dot(f.normal) * (n.dot(centre) + piece.plane[3]) > 0;  // the front is on the plane's outer side
    if (!farther || behind < 0.1 || behind > max_depth || !insideOutline(piece.outline, n, centre)) continue;
    if (!depth || behind < *depth) depth = behind;
  }
  return depth;
}

// Whether a piece is the tail of a larger parallel piece's noise: points just beyond that
// piece's band (noise grows with range, so the far end of a front row spills out of any one
// band), in front of or behind it, within both bands of it. Its handles are the larger piece's.
bool isNoiseTail(const PlanePiece& piece, const std::vector<PlanePiece>& pieces) {
  const Eigen::Vector3d n = piece.plane.head<3>();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& q : piece.outline) centre += q / double(piece.outline.size());
  for (const PlanePiece& other : pieces) {
    const Eigen::Vector3d m = other.plane.head<3>();
    if (other.points.size() <= piece.points.size() || std::abs(m.dot(n)) < std::cos(10 * M_PI / 180)) continue;
    const double apart = std::abs(m.dot(centre) + other.plane[3]);
    if (apart <= other.band + piece.band && insideOutline(other.outline, m, centre)) return true;
  }
  return false;
}

}  // namespace

std::vector<PlanePiece> findVerticalPieces(const Cloud& cloud, const FrontParams& params) {
  PlanePieceParams pieces;
  pieces.inlier_distance = params.plane_distance;
  pieces.min_area = params.min_plane_area;
  pieces.seed = params.seed;
  pieces.fit_largest_part = false;
  std::vector<PlanePiece> vertical;
  for (const Eigen::Vector3d& direction : wallDirections(cloud, params.up.normalized(), 4)) {
    pieces.direction = direction;
    std::vector<PlanePiece> found = findPlanePieces(cloud, pieces);
    std::move(found.begin(), found.end(), std::back_inserter(vertical));
  }
  return vertical;
}

std::vector<DetectedFront> findFronts(const Cloud& cloud, const std::vector<PlanePiece>& vertical, const FrontParams& params,
                                      const std::vector<std::uint64_t>& views) {
  std::vector<DetectedFront> fronts;
  for (const PlanePiece& piece : vertical) {
    if (isNoiseTail(piece, vertical)) continue;
    std::vector<DetectedFront> found = frontsOfPiece(cloud, piece, params, views);
    for (DetectedFront& f : found) f.depth = depthBehind(f, vertical, params.max_depth);
    fronts.insert(fronts.end(), found.begin(), found.end());
  }
  return fronts;
}

}  // namespace kitchenmap
