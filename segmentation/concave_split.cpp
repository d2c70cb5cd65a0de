#include "segmentation/concave_split.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <tuple>
#include <unordered_map>

#include <Eigen/Eigenvalues>

#include "core/weighted_ransac.h"

namespace kitchenmap {
namespace {

// A cell of the patch grid: its points (positions in the cluster), their centre and the normal
// of the surface there.
struct Patch {
  std::vector<std::uint32_t> members;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // zero when it has none
};

struct Grid {
  std::vector<Patch> patches;
  std::vector<Eigen::Vector3i> cells;
  std::unordered_map<std::int64_t, std::uint32_t> index;  // cell key -> patch

  static std::int64_t key(const Eigen::Vector3i& c) {
    const auto field = [](int v) { return std::int64_t(v) & 0x1fffff; };  // 21 bits per axis
    return field(c.x()) | field(c.y()) << 21 | field(c.z()) << 42;
  }
};

Grid patchesOf(const Cloud& cloud, const std::vector<std::uint32_t>& cluster, double size) {
  Grid g;
  for (std::uint32_t k = 0; k < cluster.size(); ++k) {
    const Point& p = cloud[cluster[k]];
    const Eigen::Vector3d x = p.getVector3fMap().cast<double>();
    const Eigen::Vector3i cell = (x / size).array().floor().cast<int>();
    const auto [it, added] = g.index.emplace(Grid::key(cell), std::uint32_t(g.patches.size()));
    if (added) g.patches.emplace_back(), g.cells.push_back(cell);
    Patch& patch = g.patches[it->second];
    patch.members.push_back(k);
    patch.centre += x;
    const Eigen::Vector3d n = p.getNormalVector3fMap().cast<double>();
    if (n.allFinite()) patch.normal += n;  // only its direction is used: the side the sensor saw
  }
  for (Patch& patch : g.patches) patch.centre /= double(patch.members.size());
  return g;
}

// A patch's normal: the plane WRANSAC finds among the points within `radius` of its centre,
// weighted towards it. A range camera's normals from a few neighbours scatter by tens of degrees
// on surfaces seen at a slant, and a least-squares plane over the radius would bend smoothly
// round a fold, where the robust plane keeps to one side of it. When that side is not the
// patch's own (a strip of one can's side above the other can's top), the plane is fitted to the
// patch's points alone. Oriented to the side its points' own normals face.
void fitNormals(const Cloud& cloud, const std::vector<std::uint32_t>& cluster, const ConcaveSplitParams& params, Grid& g) {
  const double size = params.patch_size, radius = params.normal_radius;
  const int reach = int(std::ceil(radius / size));
  WeightedRansacParams ransac;
  ransac.inlier_distance = size / 3;
  ransac.band_sigmas = 2.5;
  std::vector<Eigen::Vector3d> near;  // the patch's own points first
  std::vector<double> weight;
  for (std::uint32_t a = 0; a < g.patches.size(); ++a) {
    Patch& patch = g.patches[a];
    near.clear(), weight.clear();
    const auto gather = [&](const Patch& from) {
      for (std::uint32_t k : from.members) {
        const Eigen::Vector3d x = cloud[cluster[k]].getVector3fMap().cast<double>();
        const double d2 = (x - patch.centre).squaredNorm() / (radius * radius);
        if (d2 < 1) near.push_back(x), weight.push_back(1 - d2);
      }
    };
    gather(patch);
    const std::size_t own = near.size();
    for (int dz = -reach; dz <= reach; ++dz)
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dx = -reach; dx <= reach; ++dx) {
          const auto it = g.index.find(Grid::key(g.cells[a] + Eigen::Vector3i(dx, dy, dz)));
          if (it != g.index.end() && it->second != a) gather(g.patches[it->second]);
        }
    Random random(params.seed, a);
    WeightedPlaneFit fit = fitPlaneWeightedRansac(near.data(), weight.data(), near.size(), ransac, random);
    std::size_t own_on_plane = 0;
    for (std::size_t k = 0; k < own; ++k) own_on_plane += std::abs(fit.normal.dot(near[k] - fit.centroid)) <= fit.band;
    if (2 * own_on_plane < own) fit = fitPlaneWeightedRansac(near.data(), weight.data(), own, ransac, random);
    const double side = fit.normal.dot(patch.normal);
    patch.normal = fit.ok && side != 0 ? (side > 0 ? fit.normal : Eigen::Vector3d(-fit.normal)) : Eigen::Vector3d::Zero();
  }
}

// Two patches whose normals differ meet in a fold when their normals converge:
// (n_a - n_b) . (c_a - c_b) < 0, the convexity criterion of LCCP (Stein et al.). Normals more
// than 120 degrees apart are the two sides of a thin wall (a vessel's rim, seen edge-on), whose
// centres lie side by side along it, where the criterion's sign is noise: they meet convexly.
bool meetInFold(const Patch& a, const Patch& b) {
  return a.normal.dot(b.normal) > -0.5 && (a.normal - b.normal).dot(a.centre - b.centre) < 0;
}

// Whether the line between two patches' centres runs along both their surfaces: its slope out
// of each one's plane at most `max_offset` (a sine).
bool onOnePlane(const Patch& a, const Patch& b, double max_offset) {
  const Eigen::Vector3d d = a.centre - b.centre;
  const double limit = max_offset * d.norm();
  return std::abs(a.normal.dot(d)) <= limit && std::abs(b.normal.dot(d)) <= limit;
}

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void join(std::uint32_t a, std::uint32_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// The point moments of a part, from which its size and second axis follow after merges.
struct Part {
  std::vector<std::uint32_t> patches;
  double count = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_outer = Eigen::Matrix3d::Zero();

  void absorb(Part& other) {
    patches.insert(patches.end(), other.patches.begin(), other.patches.end());
    count += other.count, sum += other.sum, sum_outer += other.sum_outer;
    other = Part{};
  }
  // Across its second principal axis: sqrt(12 variance), the width of a uniform strip.
  double secondWidth() const {
    const Eigen::Vector3d mean = sum / count;
    const Eigen::Matrix3d cov = sum_outer / count - mean * mean.transpose();
    const Eigen::Vector3d eigen = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov, Eigen::EigenvaluesOnly).eigenvalues();
    return std::sqrt(12.0 * std::max(0.0, eigen[1]));
  }
};

// Cell offsets to half of the 26 neighbours, so that every pair of neighbours is visited once.
std::vector<Eigen::Vector3i> forwardOffsets() {
  std::vector<Eigen::Vector3i> offsets;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (std::make_tuple(dz, dy, dx) > std::make_tuple(0, 0, 0)) offsets.emplace_back(dx, dy, dz);
  return offsets;
}

// How two neighbouring groups of patches meet: the neighbouring patch pairs between them, and
// of those whose normals differ, how many meet convexly and how many in a fold.
struct Meeting {
  int border = 0, convex = 0, folds = 0;
  Meeting& operator+=(const Meeting& o) { return border += o.border, convex += o.convex, folds += o.folds, *this; }
};

class Splitter {
 public:
  Splitter(const Cloud& cloud, const std::vector<std::uint32_t>& cluster, const ConcaveSplitParams& params)
      : cloud_(cloud), cluster_(cluster), params_(params), grid_(patchesOf(cloud, cluster, params.patch_size)) {}

  // Whether the cells hold enough points on average for their normals to tell a fold from noise.
  bool sampledDensely() const { return double(cluster_.size()) >= params_.min_cell_points * double(grid_.patches.size()); }

  std::vector<std::vector<std::uint32_t>> parts() {
    fitNormals(cloud_, cluster_, params_, grid_);
    findFaces();
    mergeInto(&Splitter::isCrumb);
    joinFacesByEvidence();
    mergeInto(&Splitter::isNoObject);
    return pointsOfParts();
  }

 private:
  // Patches joined along smooth meetings form faces; the sharp meetings between faces are
  // counted. Neighbouring patches alike in normal but offset along it (a can's top and the
  // lower top of the can beside it) are a step: neither smooth nor evidence.
  void findFaces() {
    const double min_cos = std::cos(params_.fold_angle_degrees * M_PI / 180.0);
    const double max_offset = std::sin(params_.fold_angle_degrees * M_PI / 180.0);
    const auto offsets = forwardOffsets();
    UnionFind faces(grid_.patches.size());
    std::vector<std::pair<std::uint32_t, std::uint32_t>> neighbours, sharp;
    for (std::uint32_t a = 0; a < grid_.patches.size(); ++a)
      for (const Eigen::Vector3i& o : offsets) {
        const auto it = grid_.index.find(Grid::key(grid_.cells[a] + o));
        if (it == grid_.index.end()) continue;
        const std::uint32_t b = it->second;
        neighbours.emplace_back(a, b);
        const Patch &pa = grid_.patches[a], &pb = grid_.patches[b];
        if (pa.normal.squaredNorm() == 0 || pb.normal.squaredNorm() == 0) continue;
        if (pa.normal.dot(pb.normal) < min_cos) sharp.emplace_back(a, b);
        else if (onOnePlane(pa, pb, max_offset)) faces.join(a, b);
      }
    part_of_.resize(grid_.patches.size());
    parts_.resize(grid_.patches.size());
    for (std::uint32_t a = 0; a < grid_.patches.size(); ++a) {
      part_of_[a] = faces.find(a);
      Part& part = parts_[part_of_[a]];
      part.patches.push_back(a);
      for (std::uint32_t k : grid_.patches[a].members) {
        const Eigen::Vector3d x = cloud_[cluster_[k]].getVector3fMap().cast<double>();
        part.count += 1, part.sum += x, part.sum_outer += x * x.transpose();
      }
    }
    const auto meet = [&](std::uint32_t a, std::uint32_t b, const Meeting& m) {
      const std::uint32_t fa = part_of_[a], fb = part_of_[b];
      if (fa != fb) meetings_[fa][fb] += m, meetings_[fb][fa] += m;
    };
    for (const auto& [a, b] : neighbours) meet(a, b, Meeting{1, 0, 0});
    for (const auto& [a, b] : sharp) meet(a, b, meetInFold(grid_.patches[a], grid_.patches[b]) ? Meeting{0, 0, 1} : Meeting{0, 1, 0});
  }

  bool isCrumb(const Part& p) const { return p.count < double(params_.min_part_points); }
  bool isNoObject(const Part& p) const { return isCrumb(p) || p.secondWidth() < params_.min_part_width; }

  // Faces become parts, the two with the best balance of convex meetings over folds first. The
  // meetings of a joined part with every other add up, so that a face meeting two touching
  // objects convexly (the seam where their tops meet) joins the one it meets best, and that
  // one's folds with the other keep the two apart. Faces too thin to be objects take no part: a
  // handle meets its mug in folds, and joins it at the end by the border they share.
  void joinFacesByEvidence() {
    for (;;) {
      std::uint32_t a = 0, b = 0;
      int best = 0;
      for (const auto& [x, row] : meetings_)
        for (const auto& [y, m] : row)
          if (x < y && m.convex - m.folds > best && !isNoObject(parts_[x]) && !isNoObject(parts_[y]))
            best = m.convex - m.folds, a = x, b = y;
      if (best <= 0) return;
      join(b, a);
    }
  }

  // Smallest first, each part that `is` so joins the neighbour it shares most patch pairs with
  // (or, without one, the part of the nearest patch) until none is left or one part.
  void mergeInto(bool (Splitter::*is)(const Part&) const) {
    for (;;) {
      std::uint32_t smallest = 0;
      double fewest = 1e300;
      std::size_t live = 0;
      for (std::uint32_t p = 0; p < parts_.size(); ++p) {
        if (parts_[p].count == 0) continue;
        ++live;
        if ((this->*is)(parts_[p]) && parts_[p].count < fewest) fewest = parts_[p].count, smallest = p;
      }
      if (live <= 1 || fewest == 1e300) return;
      join(smallest, neighbourOf(smallest));
    }
  }

  // Part `from` becomes part of `into`, with its patches and meetings.
  void join(std::uint32_t from, std::uint32_t into) {
    for (std::uint32_t a : parts_[from].patches) part_of_[a] = into;
    parts_[into].absorb(parts_[from]);
    for (const auto& [c, m] : meetings_[from]) {
      meetings_[c].erase(from);
      if (c == into) continue;
      meetings_[into][c] += m, meetings_[c][into] += m;
    }
    meetings_.erase(from);
  }

  std::uint32_t neighbourOf(std::uint32_t part) const {
    const auto it = meetings_.find(part);
    if (it == meetings_.end() || it->second.empty()) return partOfNearestPatch(part);
    return std::max_element(it->second.begin(), it->second.end(),
                            [](const auto& x, const auto& y) { return x.second.border < y.second.border; })->first;
  }

  std::uint32_t partOfNearestPatch(std::uint32_t part) const {
    const Eigen::Vector3d centre = parts_[part].sum / parts_[part].count;
    double nearest = 1e300;
    std::uint32_t best = part;
    for (std::uint32_t a = 0; a < grid_.patches.size(); ++a) {
      const double d = (grid_.patches[a].centre - centre).squaredNorm();
      if (part_of_[a] != part && d < nearest) nearest = d, best = part_of_[a];
    }
    return best;
  }

  std::vector<std::vector<std::uint32_t>> pointsOfParts() const {
    std::vector<std::vector<std::uint32_t>> points;
    for (const Part& part : parts_) {
      if (part.count == 0) continue;
      points.emplace_back();
      for (std::uint32_t a : part.patches)
        for (std::uint32_t k : grid_.patches[a].members) points.back().push_back(cluster_[k]);
      std::sort(points.back().begin(), points.back().end());
    }
    return points;
  }

  const Cloud& cloud_;
  const std::vector<std::uint32_t>& cluster_;
  const ConcaveSplitParams& params_;
  Grid grid_;
  std::vector<std::uint32_t> part_of_;                               // patch -> part
  std::vector<Part> parts_;                                          // indexed by a root patch; empty once joined
  std::map<std::uint32_t, std::map<std::uint32_t, Meeting>> meetings_;  // between parts, symmetric
};

}  // namespace

std::vector<std::vector<std::uint32_t>> splitAtConcaveFolds(const Cloud& cloud, const std::vector<std::uint32_t>& cluster,
                                                            const ConcaveSplitParams& params) {
  if (cluster.empty()) return {};
  Splitter splitter(cloud, cluster, params);
  if (!splitter.sampledDensely()) return {cluster};
  return splitter.parts();
}

}  // namespace kitchenmap
