#include "classification/object_features.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include "classification/pair_features.h"
#include "core/errors.h"
#include "core/normals.h"
#include "core/outlier_removal.h"
#include "core/random.h"
#include "resampling/rmls.h"

namespace kitchenmap {
namespace {

int binOf(double value, double lo, double hi, int bins) {
  return std::clamp(int(std::floor((value - lo) / (hi - lo) * bins)), 0, bins - 1);
}

// Every k-th point, so that at most `max_points` remain.
Cloud thinned(const Cloud& points, int max_points) {
  const std::size_t stride = (points.size() + std::size_t(max_points) - 1) / std::size_t(max_points);
  if (stride <= 1) return points;
  Cloud out;
  for (std::size_t i = 0; i < points.size(); i += stride) out.push_back(points[i]);
  return out;
}

// The preprocessing that real scans get: outlier removal, then RMLS resampling, each where enabled.
Cloud preprocessed(const Cloud& points, const FeatureParams& p) {
  Cloud cloud = points;
  if (p.outlier_stddev > 0 && cloud.size() > 21) {
    const OutlierRemovalParams outliers{20, p.outlier_stddev, 1};
    cloud = selectPoints(fromCloud(cloud), findStatisticalOutliers(cloud, outliers).inlier).cloud;
  }
  if (p.resample_step > 0) cloud = resampleObjectPoints(cloud, p.resample_step, p.seed);
  return cloud;
}

void orientNormals(Cloud& cloud, const NormalParams& p) {
  estimateNormals(cloud, p);
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  for (const Point& q : cloud) centroid += q.getVector3fMap();
  centroid /= float(cloud.size());
  for (Point& q : cloud)
    if (q.getNormalVector3fMap().dot(q.getVector3fMap() - centroid) < 0) q.getNormalVector3fMap() *= -1;
}

void pairHistogram(const Cloud& cloud, const FeatureParams& p, double diagonal, double* out) {
  std::vector<std::uint32_t> usable;
  for (std::uint32_t i = 0; i < cloud.size(); ++i)
    if (cloud[i].getNormalVector3fMap().allFinite()) usable.push_back(i);
  if (usable.size() < 2) return;
  Random random(p.seed, cloud.size());
  const int a = p.angle_bins;
  double total = 0;
  for (int k = 0; k < p.pairs; ++k) {
    const Point& s = cloud[usable[random.next() % usable.size()]];
    const Point& t = cloud[usable[random.next() % usable.size()]];
    const auto f = pairFeatures(s.getVector3fMap().cast<double>(), s.getNormalVector3fMap().cast<double>(),
                                t.getVector3fMap().cast<double>(), t.getNormalVector3fMap().cast<double>());
    if (!f) continue;
    const int index = ((binOf((*f)[0], 0, diagonal, p.distance_bins) * a + binOf((*f)[1], -1, 1, a)) * a +
                       binOf((*f)[2], -M_PI, M_PI, a)) * a + binOf((*f)[3], -1, 1, a);
    out[index] += 1;
    total += 1;
  }
  if (total > 0)
    for (std::size_t i = 0; i < std::size_t(p.distance_bins) * a * a * a; ++i) out[i] /= total;
}

// The points seen from above in their principal axes: the footprint's box in that frame.
struct Footprint {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Matrix2d axes = Eigen::Matrix2d::Identity();  // columns
  Eigen::AlignedBox2d box;                               // in the axes' frame, about the mean
  Eigen::Vector2d local(const Point& q) const { return axes.transpose() * (Eigen::Vector2d(q.x, q.y) - mean); }
};

Footprint footprintOf(const Cloud& cloud) {
  Footprint f;
  for (const Point& q : cloud) f.mean += Eigen::Vector2d(q.x, q.y);
  f.mean /= double(cloud.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const Point& q : cloud) {
    const Eigen::Vector2d d = Eigen::Vector2d(q.x, q.y) - f.mean;
    cov += d * d.transpose();
  }
  f.axes = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov).eigenvectors();
  for (const Point& q : cloud) f.box.extend(f.local(q));
  return f;
}

// The footprint's larger and smaller side.
Eigen::Vector2d footprintExtents(const Footprint& f) {
  const Eigen::Vector2d e = f.box.sizes();
  return {std::max(e.x(), e.y()), std::min(e.x(), e.y())};
}

// Open or closed at the top. Of the points over the middle of the footprint (within half its
// half-sides of its centre): their share of all points, the share of them near the top (within
// 15% of the height) and their mean depth below the top relative to the height. A can's lid or a
// box's top lies at the top; a mug's, glass's or bowl's inside lies below it.
void topOpenness(const Cloud& cloud, const Footprint& f, const Eigen::AlignedBox3d& box, double* out) {
  const double height = std::max(box.sizes().z(), 1e-6);
  const Eigen::Vector2d centre = f.box.center(), half = f.box.sizes() / 2;
  std::size_t inner = 0, near_top = 0;
  double depth = 0;
  for (const Point& q : cloud) {
    const Eigen::Vector2d a = (f.local(q) - centre).cwiseAbs();
    if (a.x() > 0.5 * half.x() || a.y() > 0.5 * half.y()) continue;
    const double below = (box.max().z() - q.z) / height;
    ++inner;
    near_top += below < 0.15;
    depth += below;
  }
  out[0] = double(inner) / double(cloud.size());
  out[1] = inner ? double(near_top) / double(inner) : 0.0;
  out[2] = inner ? depth / double(inner) : 0.0;
}

// The object's width in `slices` equal height bands, each relative to the widest band: a
// bottle's neck, a bowl's flare and a can's straight side tell apart shapes of one size.
void widthProfile(const Cloud& cloud, const Eigen::AlignedBox3d& box, int slices, double* out) {
  if (slices <= 0) return;
  std::vector<Eigen::AlignedBox2d> bands(static_cast<std::size_t>(slices));
  for (const Point& q : cloud) bands[std::size_t(binOf(q.z, box.min().z(), box.max().z() + 1e-9, slices))].extend(Eigen::Vector2d(q.x, q.y));
  double widest = 0;
  for (const auto& b : bands) widest = std::max(widest, b.isEmpty() ? 0.0 : b.sizes().norm());
  for (int k = 0; k < slices; ++k) out[k] = widest > 0 && !bands[k].isEmpty() ? bands[k].sizes().norm() / widest : 0.0;
}

// Hue in [0, 1) of an sRGB colour (0 for greys).
double hueOf(const Point& q) {
  const double r = q.r / 255.0, g = q.g / 255.0, b = q.b / 255.0;
  const double hi = std::max({r, g, b}), lo = std::min({r, g, b});
  if (hi - lo < 1e-6) return 0;
  double h = hi == r ? (g - b) / (hi - lo) : hi == g ? 2 + (b - r) / (hi - lo) : 4 + (r - g) / (hi - lo);
  h /= 6;
  return h < 0 ? h + 1 : h;
}

}  // namespace

std::size_t FeatureParams::size() const {
  return std::size_t(distance_bins) * angle_bins * angle_bins * angle_bins + curvature_bins + (color ? hue_bins : 0) + 3 +
         std::size_t(profile_slices) + (top_openness ? 3 : 0);
}

std::vector<std::pair<std::size_t, std::size_t>> FeatureParams::histograms() const {
  const std::size_t pairs_end = std::size_t(distance_bins) * angle_bins * angle_bins * angle_bins;
  const std::size_t curvature_end = pairs_end + std::size_t(curvature_bins);
  std::vector<std::pair<std::size_t, std::size_t>> out = {{0, pairs_end}, {pairs_end, curvature_end}};
  if (color) out.push_back({curvature_end, curvature_end + std::size_t(hue_bins)});
  return out;
}

nlohmann::json toJson(const FeatureParams& p) {
  return {{"pairs", p.pairs}, {"distance_bins", p.distance_bins}, {"angle_bins", p.angle_bins},
          {"curvature_bins", p.curvature_bins}, {"max_curvature", p.max_curvature}, {"hue_bins", p.hue_bins},
          {"color", p.color}, {"normal_radius", p.normal_radius}, {"max_points", p.max_points}, {"profile_slices", p.profile_slices},
          {"top_openness", p.top_openness}, {"outlier_stddev", p.outlier_stddev}, {"resample_step", p.resample_step},
          {"seed", p.seed}};
}

FeatureParams featureParamsFromJson(const nlohmann::json& j, const std::string& source) {
  FeatureParams p;
  try {
    p.pairs = j.at("pairs").get<int>();
    p.distance_bins = j.at("distance_bins").get<int>();
    p.angle_bins = j.at("angle_bins").get<int>();
    p.curvature_bins = j.at("curvature_bins").get<int>();
    p.max_curvature = j.at("max_curvature").get<double>();
    p.hue_bins = j.at("hue_bins").get<int>();
    p.color = j.at("color").get<bool>();
    p.normal_radius = j.at("normal_radius").get<double>();
    p.max_points = j.at("max_points").get<int>();
    p.profile_slices = j.at("profile_slices").get<int>();
    p.seed = j.at("seed").get<std::uint64_t>();
    // Absent in model files from before these were configurable: off.
    p.top_openness = j.value("top_openness", false);
    p.outlier_stddev = j.value("outlier_stddev", 0.0);
    p.resample_step = j.value("resample_step", 0.0);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source, std::string("feature parameters: ") + e.what());
  }
  if (p.pairs < 1 || p.distance_bins < 1 || p.angle_bins < 1 || p.curvature_bins < 1 || p.hue_bins < 1 || p.max_points < 10 || p.profile_slices < 0 ||
      !(p.normal_radius > 0) || !(p.max_curvature > 0) || p.outlier_stddev < 0 || p.resample_step < 0)
    throw InputError(source, "feature parameters out of range");
  return p;
}

Cloud resampleObjectPoints(const Cloud& points, double step, std::uint64_t seed) {
  if (points.size() < 10) return points;
  RmlsParams rmls;
  rmls.step = step;
  rmls.radius_in_steps = 3;
  rmls.min_backing = 0;
  rmls.threads = 1;  // objects are handled in parallel by the callers
  rmls.seed = static_cast<unsigned>(seed);
  Cloud resampled = resampleRmls(fromCloud(points), rmls).cloud.cloud;
  return resampled.size() >= 10 ? resampled : points;
}

std::vector<double> objectFeatures(const Cloud& points, const FeatureParams& p, std::optional<double> support_z) {
  std::vector<double> out(p.size(), 0.0);
  if (points.size() < 10) return out;
  Cloud cloud = thinned(preprocessed(points, p), p.max_points);
  NormalParams normals;
  normals.radius = p.normal_radius;
  normals.threads = 1;  // objects are classified in parallel by the caller
  orientNormals(cloud, normals);
  Eigen::AlignedBox3d box;
  for (const Point& q : cloud) box.extend(q.getVector3fMap().cast<double>());
  pairHistogram(cloud, p, box.sizes().norm(), out.data());
  double* second = out.data() + std::size_t(p.distance_bins) * p.angle_bins * p.angle_bins * p.angle_bins;
  std::size_t curved = 0, coloured = 0;
  for (const Point& q : cloud) {
    if (std::isfinite(q.curvature)) second[binOf(q.curvature, 0, p.max_curvature, p.curvature_bins)] += 1, ++curved;
    if (p.color) second[p.curvature_bins + binOf(hueOf(q), 0, 1, p.hue_bins)] += 1, ++coloured;
  }
  for (int k = 0; k < p.curvature_bins; ++k) second[k] /= std::max<std::size_t>(1, curved);
  if (p.color)
    for (int k = 0; k < p.hue_bins; ++k) second[p.curvature_bins + k] /= std::max<std::size_t>(1, coloured);
  // Upright size: height, and the footprint's larger and smaller side along its main axes, in
  // decimetres.
  double* size = second + p.curvature_bins + (p.color ? p.hue_bins : 0);
  const Footprint f = footprintOf(cloud);
  const Eigen::Vector2d footprint = footprintExtents(f);
  size[0] = 10 * (box.max().z() - std::min(box.min().z(), support_z.value_or(box.min().z())));
  size[1] = 10 * footprint.x();
  size[2] = 10 * footprint.y();
  widthProfile(cloud, box, p.profile_slices, size + 3);
  if (p.top_openness) topOpenness(cloud, f, box, size + 3 + p.profile_slices);
  return out;
}

}  // namespace kitchenmap
