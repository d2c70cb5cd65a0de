#include "core/detail/kdtree.h"

#include <algorithm>

#include "core/parallel.h"

namespace kitchenmap::detail {
namespace {

constexpr std::uint32_t kLeafSize = 24;

}  // namespace

// The running state of one k-NN search. Candidates closer than the current k-th best are
// appended unsorted; whenever twice k have gathered, a selection keeps the k nearest and
// tightens the k-th best. Cheaper than keeping them sorted on every insertion.
struct KdTree::Search {
  const float* q;
  std::size_t k;
  std::vector<std::pair<float, std::uint32_t>>& found;
  float kth;  // the k-th best distance so far, or the caller's bound

  void add(float d, std::uint32_t index) {
    found.emplace_back(d, index);
    if (found.size() >= 2 * k) keepNearest();
  }

  void keepNearest() {
    if (found.size() <= k) return;
    std::nth_element(found.begin(), found.begin() + (k - 1), found.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    found.resize(k);
    kth = found.back().first;
  }
};

// Building works on a packed copy of the points, 16 bytes each, so that the selections that
// split every node move contiguous memory instead of chasing indices into the cloud.
struct KdTree::Entry {
  float p[3];
  std::uint32_t index;
};

KdTree::KdTree(const Cloud& cloud, int threads) : order_(cloud.size()) {
  if (cloud.empty()) return;
  std::vector<Entry> entries(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) entries[i] = {{cloud[i].x, cloud[i].y, cloud[i].z}, static_cast<std::uint32_t>(i)};
  // Median splits make the shape depend on the point count alone, so every node has a fixed
  // slot (children of i at 2i + 1 and 2i + 2) and subtrees can be built in parallel.
  // Subtrees at level `depth` hold at most kLeafSize + 1 points, so leaves lie at level
  // depth + 1 at the deepest: 2^(depth + 2) - 1 slots.
  int depth = 0;
  while ((cloud.size() >> depth) > kLeafSize) ++depth;
  nodes_.resize((std::size_t(4) << depth) - 1);
#pragma omp parallel num_threads(threadCount(threads))
#pragma omp single
  build(0, entries.data(), 0, static_cast<std::uint32_t>(entries.size()), 0);
  x_.resize(cloud.size());
  y_.resize(cloud.size());
  z_.resize(cloud.size());
  for (std::size_t i = 0; i < entries.size(); ++i) {
    x_[i] = entries[i].p[0];
    y_[i] = entries[i].p[1];
    z_[i] = entries[i].p[2];
    order_[i] = entries[i].index;
  }
}

void KdTree::build(std::uint32_t node, Entry* entries, std::uint32_t begin, std::uint32_t end, int depth) {
  Node& self = nodes_[node];
  if (end - begin <= kLeafSize) {
    self.axis = kLeaf;
    self.begin = begin;
    self.end = end;
    return;
  }
  float lo[3] = {entries[begin].p[0], entries[begin].p[1], entries[begin].p[2]};
  float hi[3] = {lo[0], lo[1], lo[2]};
  for (std::uint32_t i = begin + 1; i < end; ++i)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], entries[i].p[a]);
      hi[a] = std::max(hi[a], entries[i].p[a]);
    }
  const int axis = (hi[0] - lo[0] >= hi[1] - lo[1]) ? (hi[0] - lo[0] >= hi[2] - lo[2] ? 0 : 2) : (hi[1] - lo[1] >= hi[2] - lo[2] ? 1 : 2);
  const std::uint32_t mid = begin + (end - begin) / 2;
  std::nth_element(entries + begin, entries + mid, entries + end,
                   [axis](const Entry& a, const Entry& b) { return a.p[axis] < b.p[axis]; });
  // Points before mid are <= the split and points from mid on are >= it.
  self.axis = static_cast<std::uint32_t>(axis);
  self.split = entries[mid].p[axis];
  constexpr int kTaskDepth = 4;  // 16 subtrees are enough to keep 2-8 threads busy
  if (depth >= kTaskDepth) {
    build(2 * node + 1, entries, begin, mid, depth + 1);
    build(2 * node + 2, entries, mid, end, depth + 1);
    return;
  }
#pragma omp task
  build(2 * node + 1, entries, begin, mid, depth + 1);
  build(2 * node + 2, entries, mid, end, depth + 1);
#pragma omp taskwait
}

std::size_t KdTree::nearest(const float* q, std::size_t k, std::uint32_t* indices, float* squared_distances) const {
  std::vector<std::pair<float, std::uint32_t>> found;
  gatherNearest(q, k, std::numeric_limits<float>::max(), found);
  // Sorted by distance, then index: results do not depend on the order leaves were visited in.
  std::sort(found.begin(), found.end());
  for (std::size_t j = 0; j < found.size(); ++j) {
    squared_distances[j] = found[j].first;
    indices[j] = found[j].second;
  }
  return found.size();
}

void KdTree::gatherNearest(const float* q, std::size_t k, float squared_bound,
                           std::vector<std::pair<float, std::uint32_t>>& found) const {
  found.clear();
  if (k == 0 || order_.empty()) return;
  Search s{q, std::min(k, order_.size()), found, squared_bound};
  float offsets[3] = {0, 0, 0};
  searchNearest(0, s, 0.0f, offsets);
  s.keepNearest();
}

// Descends the nearer side first; the farther side is visited only when the box distance
// (accumulated per axis, as in FLANN and nanoflann) can still beat the k-th best.
void KdTree::searchNearest(std::uint32_t node, Search& s, float min_sq, float* offsets) const {
  const Node& n = nodes_[node];
  if (n.axis == kLeaf) {
    const float qx = s.q[0], qy = s.q[1], qz = s.q[2];
    float d[kLeafSize];
    const std::uint32_t count = n.end - n.begin;
    for (std::uint32_t j = 0; j < count; ++j) {  // vectorisable: no branch
      const float dx = qx - x_[n.begin + j], dy = qy - y_[n.begin + j], dz = qz - z_[n.begin + j];
      d[j] = dx * dx + dy * dy + dz * dz;
    }
    for (std::uint32_t j = 0; j < count; ++j)
      if (d[j] < s.kth) s.add(d[j], order_[n.begin + j]);
    return;
  }
  const float diff = s.q[n.axis] - n.split;
  const std::uint32_t near = diff < 0 ? 2 * node + 1 : 2 * node + 2;
  const std::uint32_t far = diff < 0 ? 2 * node + 2 : 2 * node + 1;
  searchNearest(near, s, min_sq, offsets);
  const float old = offsets[n.axis];
  const float far_sq = min_sq - old * old + diff * diff;
  if (far_sq < s.kth) {
    offsets[n.axis] = diff;
    searchNearest(far, s, far_sq, offsets);
    offsets[n.axis] = old;
  }
}

void KdTree::withinRadius(const float* q, float squared_radius, std::vector<std::pair<std::uint32_t, float>>& out) const {
  if (!order_.empty()) searchRadius(0, q, squared_radius, out);
}

void KdTree::searchRadius(std::uint32_t node, const float* q, float squared_radius,
                          std::vector<std::pair<std::uint32_t, float>>& out) const {
  const Node& n = nodes_[node];
  if (n.axis == kLeaf) {
    for (std::uint32_t i = n.begin; i < n.end; ++i) {
      const float dx = q[0] - x_[i], dy = q[1] - y_[i], dz = q[2] - z_[i];
      const float d = dx * dx + dy * dy + dz * dz;
      if (d <= squared_radius) out.emplace_back(order_[i], d);
    }
    return;
  }
  const float diff = q[n.axis] - n.split;
  const std::uint32_t near = diff < 0 ? 2 * node + 1 : 2 * node + 2;
  const std::uint32_t far = diff < 0 ? 2 * node + 2 : 2 * node + 1;
  searchRadius(near, q, squared_radius, out);
  if (diff * diff <= squared_radius) searchRadius(far, q, squared_radius, out);
}

}  // namespace kitchenmap::detail
