#include "registration/registration.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include "core/features.h"
#include "core/knn.h"
#include "core/line_of_sight.h"
#include "core/normals.h"
#include "core/plane_projection.h"
#include "core/pca_alignment.h"
#include "core/voxel_reduction.h"

namespace kitchenmap {

struct PreparedCloud {
  Cloud points;    // voxel centroids with normals and curvature
  Cloud data;      // the feature points plus an even subset: what drives the iteration
  Cloud coarse;    // a coarser reduction for the global alignment's descriptors
  std::vector<bool> border;  // of `points`, where the sensor's view of the surface ends; with reject_border_matches or a known sensor
  double voxel = 0;
  double coarse_spacing = 0;        // median point spacing of `coarse`
  bool color = false;
  std::unique_ptr<KnnIndex> index;  // over `points`
  std::unique_ptr<LineOfSight> sight;  // what its sensor saw, when known: for telling a pose it contradicts
};

namespace {

using Clock = std::chrono::steady_clock;

// Every occupied cell of a grid with `cell` metres keeps its first point (in cloud order).
std::vector<std::uint32_t> evenSubset(const Cloud& cloud, double cell) {
  std::vector<std::pair<std::array<std::int64_t, 3>, std::uint32_t>> keyed;
  keyed.reserve(cloud.size());
  for (std::uint32_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud[i].getVector3fMap();
    keyed.push_back({{std::int64_t(std::floor(p.x() / cell)), std::int64_t(std::floor(p.y() / cell)),
                      std::int64_t(std::floor(p.z() / cell))}, i});
  }
  std::stable_sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::uint32_t> chosen;
  for (std::size_t i = 0; i < keyed.size(); ++i)
    if (i == 0 || keyed[i].first != keyed[i - 1].first) chosen.push_back(keyed[i].second);
  std::sort(chosen.begin(), chosen.end());
  return chosen;
}

// Step 5: the points of high curvature (at most max_feature_share of the budget, highest
// first) and an even subset for the rest, so that flat regions still constrain the pose.
Cloud selectDataPoints(const KnnIndex& index, const RegistrationParams& params) {
  const Cloud& points = index.cloud();
  if (points.size() <= params.data_points) return points;
  const EdgeResult edges = findEdgePoints(points, EdgeParams{params.feature_stddev});
  std::vector<std::uint32_t> features;
  for (std::uint32_t i = 0; i < points.size(); ++i)
    if (edges.edge[i]) features.push_back(i);
  const std::size_t feature_budget = std::size_t(params.max_feature_share * double(params.data_points));
  if (features.size() > feature_budget) {
    std::stable_sort(features.begin(), features.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return points[a].curvature > points[b].curvature; });
    features.resize(feature_budget);
  }
  // Points on a surface grow with the inverse square of the cell.
  const std::size_t even_budget = std::max<std::size_t>(1, params.data_points - features.size());
  const double voxel_area = double(points.size()) / double(even_budget);
  std::vector<std::uint32_t> even = evenSubset(points, std::sqrt(voxel_area) * medianPointSpacing(index));
  std::vector<char> take(points.size(), 0);
  for (std::uint32_t i : features) take[i] = 1;
  for (std::uint32_t i : even) take[i] = 1;
  Cloud data;
  for (std::uint32_t i = 0; i < points.size(); ++i)
    if (take[i]) data.push_back(points[i]);
  return data;
}

IcpComponents makeComponents(const RegistrationParams& params, const PreparedCloud& target, bool color, bool drop_border_matches) {
  const double voxel = target.voxel;
  IcpComponents c;
  if (params.correspondence == CorrespondenceKind::Feature) {
    FeatureWeights w;
    w.color = color ? params.color_weight_in_voxels * voxel : 0.0;
    w.normal = params.normal_weight_in_voxels * voxel;
    w.curvature = params.curvature_weight_in_voxels * voxel;
    c.search = makeNearestFeatureSearch(w, params.threads);
  } else {
    c.search = makeNearestPointSearch(params.threads);
  }
  switch (params.rejection) {
    case RejectionKind::None: c.rejector = makeNoRejection(); break;
    case RejectionKind::Distance: c.rejector = makeDistanceRejection(params.max_distance_in_voxels * voxel); break;
    case RejectionKind::Statistical: c.rejector = makeStatisticalRejection(voxel); break;
  }
  if (drop_border_matches) c.rejector = makeBorderRejection(target.border, std::move(c.rejector));
  switch (params.estimator) {
    case EstimatorKind::Svd: c.estimator = makeSvdEstimator(); break;
    case EstimatorKind::PointToPlane: c.estimator = makePointToPlaneEstimator(); break;
    case EstimatorKind::RobustPointToPlane:
      c.estimator = makeRobustPointToPlaneEstimator(params.loss, params.loss_scale_in_voxels * voxel);
      break;
  }
  return c;
}

struct Fit {
  double fitness = 0, rmse = 0;
  Eigen::Matrix<double, 6, 6> hessian = Eigen::Matrix<double, 6, 6>::Zero();  // point-to-plane, (w, v) in the source frame
};

// A source point fits when a target point is within `distance` and their surfaces agree (normals
// within 45 degrees, either sign: each scan orients them towards its own sensor). The normal
// test keeps smooth surfaces that merely slide over each other from counting as overlap.
Fit measureFit(const PreparedCloud& source, const PreparedCloud& target, const Eigen::Matrix4d& t, double distance) {
  constexpr float kMinNormalAgreement = 0.7071f;
  const Eigen::Matrix3f r = t.topLeftCorner<3, 3>().cast<float>();
  const Eigen::Vector3f tr = t.topRightCorner<3, 1>().cast<float>();
  const float limit = float(distance * distance);
  std::vector<std::int64_t> match(source.points.size(), -1);
  std::vector<float> squared(source.points.size(), 0.f);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(source.points.size()); ++i) {
    const Point& p = source.points[i];
    std::uint32_t idx;
    float sq;
    if (target.index->nearest(r * p.getVector3fMap() + tr, 1, &idx, &sq) != 1 || sq > limit) continue;
    const float agreement = (r * p.getNormalVector3fMap()).dot(target.points[idx].getNormalVector3fMap());
    if (std::isfinite(agreement) && std::abs(agreement) < kMinNormalAgreement) continue;
    match[i] = idx;
    squared[i] = sq;
  }
  // Summed in point order, so that the figures do not depend on the thread count.
  Fit f;
  std::size_t hits = 0;
  double sum_sq = 0;
  const Eigen::Matrix3d rt = t.topLeftCorner<3, 3>().transpose();
  for (std::size_t i = 0; i < source.points.size(); ++i) {
    if (match[i] < 0) continue;
    ++hits;
    sum_sq += squared[i];
    const Eigen::Vector3d n = rt * target.points[std::size_t(match[i])].getNormalVector3fMap().cast<double>();
    if (!n.allFinite()) continue;
    Eigen::Matrix<double, 6, 1> j;
    j << source.points[i].getVector3fMap().cast<double>().cross(n), n;
    f.hessian.noalias() += j * j.transpose();
  }
  if (!source.points.empty()) f.fitness = double(hits) / double(source.points.size());
  if (hits) f.rmse = std::sqrt(sum_sq / double(hits));
  return f;
}

struct Start {
  Eigen::Matrix4d transform;
  double overlap;
  std::string name;
};

// Points sampled for the cheap figures of a pose; the slide search's coarse pass samples a
// quarter of them, as it scores hundreds of poses per registration.
constexpr std::size_t kOverlapSamples = 2000;
constexpr std::size_t kSeenThroughSamples = 2 * kOverlapSamples;
constexpr std::size_t kCoarseSamples = kOverlapSamples / 4;

double overlapOf(const PreparedCloud& source, const PreparedCloud& target, const Eigen::Matrix4d& t, double distance) {
  return overlapShare(source.points, t, *target.index, distance, kOverlapSamples);
}

// The share of up to `samples` evenly spread `points`, moved by `t` into the frame of `viewer`,
// that lie where its sensor saw beyond them: surfaces the viewer looked through cannot be there.
double seenThroughShare(const Cloud& points, const PreparedCloud& viewer, const Eigen::Matrix4d& t, std::size_t samples) {
  if (points.empty()) return 0;
  const std::size_t stride = std::max<std::size_t>(1, points.size() / samples);
  const Eigen::Matrix3d r = t.topLeftCorner<3, 3>();
  const Eigen::Vector3d tr = t.topRightCorner<3, 1>();
  std::size_t through = 0, checked = 0;
  for (std::size_t i = 0; i < points.size(); i += stride, ++checked)
    if (viewer.sight->sightOf(r * points[i].getVector3fMap().cast<double>() + tr) == LineOfSight::Sight::Empty) ++through;
  return double(through) / double(checked);
}

// Both ways: the source's points in the target's view and the target's in the source's.
double seenThrough(const PreparedCloud& source, const PreparedCloud& target, const Eigen::Matrix4d& t,
                   std::size_t samples = kSeenThroughSamples) {
  return seenThroughShare(source.points, target, t, samples) + seenThroughShare(target.points, source, t.inverse(), samples);
}

Start globalStart(const PreparedCloud& source, const PreparedCloud& target, const RegistrationParams& params,
                  double distance) {
  GlobalAlignmentParams g = params.global;
  g.seed = params.seed;
  g.threads = params.threads;
  g.spacing = std::max(source.coarse_spacing, target.coarse_spacing);
  const GlobalAlignmentResult r = alignByFeatures(source.coarse, target.coarse, g);
  if (!r.found) return {Eigen::Matrix4d::Identity(), -1.0, "global"};
  return {r.transform, overlapOf(source, target, r.transform, distance), "global"};
}

// Step 2 without a given pose: identity or the best PCA hypothesis, whichever overlaps more.
Start coarseStart(const PreparedCloud& source, const PreparedCloud& target, double distance) {
  Start identity{Eigen::Matrix4d::Identity(), overlapOf(source, target, Eigen::Matrix4d::Identity(), distance), "identity"};
  PcaAlignmentParams pca;
  pca.overlap_distance = distance;
  const PcaAlignmentResult p = alignByPca(source.points, target.points, pca);
  if (p.overlap > identity.overlap) return {p.transform, p.overlap, "pca"};
  return identity;
}

// The figures of r.transform: fitness, rmse and information.
void measureResult(const PreparedCloud& source, const PreparedCloud& target, RegistrationResult& r) {
  const Fit fit = measureFit(source, target, r.transform, r.inlier_distance);
  r.fitness = fit.fitness;
  r.rmse = fit.rmse;
  // Least-squares information: the Hessian over the noise variance (at least a quarter voxel).
  const double sigma = std::max(fit.rmse, 0.25 * target.voxel);
  r.information = fit.hessian / (sigma * sigma);
}

// Whether the pose will settle along its least fixed direction (settleAlongLeastFixed). Then ICP
// drops the matches onto the target's border: their pull towards the target's interior, which
// otherwise holds a start off along a plain row, is the settling's job, and it also leans the
// rest of the pose (docs/benchmarks.md, registration).
bool settles(const PreparedCloud& source, const PreparedCloud& target, const RegistrationParams& params) {
  return params.settle_reach_in_voxels > 0 && source.sight && target.sight;
}

RegistrationResult refine(const PreparedCloud& source, const PreparedCloud& target, const RegistrationParams& params,
                          const Start& start) {
  const double voxel = target.voxel;
  IcpParams icp;
  icp.max_iterations = params.max_iterations;
  icp.rotation_epsilon = params.rotation_epsilon;
  icp.translation_epsilon = params.translation_epsilon_in_voxels * voxel;
  const bool drop_border_matches = params.reject_border_matches || settles(source, target, params);
  const IcpState state = match(target.points, source.data,
                               makeComponents(params, target, source.color && target.color, drop_border_matches), icp,
                               Eigen::Isometry3d(start.transform));
  RegistrationResult r;
  r.transform = state.transform.matrix();
  r.iterations = state.iterations;
  r.voxel = voxel;
  r.inlier_distance = params.inlier_distance_in_voxels * voxel;
  r.initialisation = start.name;
  measureResult(source, target, r);
  if (state.failed) r.status = RegistrationStatus::Failed;
  else if (r.fitness < params.min_fitness) r.status = RegistrationStatus::LowOverlap;
  else if (!state.converged) r.status = RegistrationStatus::NotConverged;
  else r.status = RegistrationStatus::Ok;
  return r;
}

bool better(const RegistrationResult& a, const RegistrationResult& b) {
  const bool a_ok = a.status == RegistrationStatus::Ok, b_ok = b.status == RegistrationStatus::Ok;
  if (a_ok != b_ok) return a_ok;
  return a.fitness > b.fitness;
}

// How well a pose agrees with both views: the overlap, less what it puts where a sensor saw
// beyond it (weighed by seen_through_weight); from `samples` points (twice as many each way for
// what was seen through, which weighs more).
double consistencyAt(const PreparedCloud& source, const PreparedCloud& target, const Eigen::Matrix4d& t,
                     const RegistrationParams& params, double distance, std::size_t samples = kOverlapSamples) {
  return overlapShare(source.points, t, *target.index, distance, samples) -
         params.seen_through_weight * seenThrough(source, target, t, 2 * samples);
}

// The source's extent along a direction of the target's frame, placed by `t`.
double extentAlong(const Cloud& source, const Eigen::Matrix4d& t, const Eigen::Vector3d& direction) {
  const Eigen::Vector3d d = t.topLeftCorner<3, 3>().transpose() * direction;
  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (const Point& p : source) {
    const double x = p.getVector3fMap().cast<double>().dot(d);
    low = std::min(low, x);
    high = std::max(high, x);
  }
  return source.empty() ? 0 : high - low;
}

struct Shift {
  Eigen::Matrix4d transform;
  double consistency;
};

// The most consistent of `t` shifted by `first_step` to `last_step` times `step`, either way,
// scored on `samples` points.
Shift mostConsistentShift(const PreparedCloud& source, const PreparedCloud& target, const RegistrationParams& params,
                          double distance, const Eigen::Matrix4d& t, const Eigen::Vector3d& step, int first_step,
                          int last_step, std::size_t samples) {
  Shift best{t, -std::numeric_limits<double>::infinity()};
  for (int k = -last_step; k <= last_step; ++k) {
    if (std::abs(k) < first_step) continue;
    Eigen::Matrix4d shifted = t;
    shifted.topRightCorner<3, 1>() += double(k) * step;
    const double c = consistencyAt(source, target, shifted, params, distance, samples);
    if (c > best.consistency) best = {shifted, c};
  }
  return best;
}

// The translation a registration fixes least, in the target's frame.
Eigen::Vector3d leastFixedDirection(const RegistrationResult& r) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(r.information.bottomRightCorner<3, 3>());
  return r.transform.topLeftCorner<3, 3>() * eigen.eigenvectors().col(0);
}

// `r` moved to `transform` without refining: its figures and status there (the search, not
// ICP's convergence, placed it).
RegistrationResult movedTo(const PreparedCloud& source, const PreparedCloud& target, const RegistrationParams& params,
                           RegistrationResult r, const Eigen::Matrix4d& transform) {
  r.transform = transform;
  measureResult(source, target, r);
  r.status = r.fitness < params.min_fitness ? RegistrationStatus::LowOverlap : RegistrationStatus::Ok;
  return r;
}

// A registration on a row of like fronts can slide along the row: the overlap barely changes,
// or even grows with the slide, and ICP is drawn towards more overlap from the true pose too.
// What each sensor saw through tells the slide: a slid scan puts its knobs, the objects on the
// counter and the row's ends where the other sensor saw beyond them. So the found pose is
// shifted along its least fixed translation, a voxel at a time on a sample of the points (then
// half a voxel either side of the best, on more of them), from min_slide up to
// slide_search_share of the source's extent each way.
// Nearer, ICP knows better: points at depth edges put the least share seen through a voxel or
// so off the true pose. The overlap alone would prefer the slide, so the contradictions weigh
// much more; and only where the most consistent shift contradicts the views less by at least
// min_seen_through_drop does it replace the found pose (as it is or refined from there,
// whichever is more consistent). Without such evidence ICP's pose stays.
RegistrationResult reconsiderSlide(const PreparedCloud& source, const PreparedCloud& target,
                                   const RegistrationParams& params, double distance, const RegistrationResult& found) {
  const bool placed = found.status == RegistrationStatus::Ok || found.status == RegistrationStatus::NotConverged;
  if (!placed || !(params.slide_search_share > 0) || !source.sight || !target.sight) return found;
  const Eigen::Vector3d step = target.voxel * leastFixedDirection(found);
  const double reach = params.slide_search_share * extentAlong(source.points, found.transform, step.normalized());
  const Shift coarse = mostConsistentShift(source, target, params, distance, found.transform, step,
                                           int(std::ceil(params.min_slide_in_voxels)),
                                           int(std::min(reach / target.voxel, 1000.0)), kCoarseSamples);
  if (!std::isfinite(coarse.consistency)) return found;
  const Shift shift = mostConsistentShift(source, target, params, distance, coarse.transform, 0.5 * step, 0, 1,
                                          kOverlapSamples);
  if (seenThrough(source, target, shift.transform) > seenThrough(source, target, found.transform) - params.min_seen_through_drop)
    return found;
  const RegistrationResult shifted = movedTo(source, target, params, found, shift.transform);
  const RegistrationResult refined = refine(source, target, params, {shift.transform, 0, found.initialisation});
  if (refined.status == RegistrationStatus::Ok &&
      (shifted.status != RegistrationStatus::Ok ||
       consistencyAt(source, target, refined.transform, params, distance) > shift.consistency))
    return refined;
  return shifted.status == RegistrationStatus::Ok ? shifted : found;
}

// The mean squared distance, truncated at `limit`, from each of `points` (moved by `t` into the
// frame of `viewer`) that the viewer's sensor saw, on or in front of its surfaces, to the
// viewer's nearest point. Points beyond its view or behind what it saw do not count: moving more
// of a cloud into the other's view does not lower this figure by itself, as it raises the overlap.
double inViewCost(const Cloud& points, const PreparedCloud& viewer, const Eigen::Matrix4d& t, double limit) {
  const Eigen::Matrix3d r = t.topLeftCorner<3, 3>();
  const Eigen::Vector3d tr = t.topRightCorner<3, 1>();
  const float limit_sq = float(limit * limit);
  std::vector<float> cost(points.size(), -1.f);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(points.size()); ++i) {
    const Eigen::Vector3d p = r * points[i].getVector3fMap().cast<double>() + tr;
    const LineOfSight::Sight sight = viewer.sight->sightOf(p);
    if (sight == LineOfSight::Sight::OutOfView || sight == LineOfSight::Sight::Hidden) continue;
    std::uint32_t idx;
    float sq = limit_sq;
    viewer.index->nearest(p.cast<float>(), 1, &idx, &sq);
    cost[i] = std::min(sq, limit_sq);
  }
  // Summed in point order, so that the figure does not depend on the thread count.
  double sum = 0;
  std::size_t counted = 0;
  for (float c : cost)
    if (c >= 0) sum += c, ++counted;
  return counted ? sum / double(counted) : double(limit_sq);
}

// ICP's matches onto a view's border and the overlap both draw a scan towards more overlap,
// along the direction the registration fixes least (a row of fronts): a step from one view to
// the next comes out short. So the pose settles along that direction, a voxel at a time up to
// settle_reach each way, where the points each sensor saw of the other cloud lie nearest to it
// (inViewCost, both ways), with a parabola through the best step and its neighbours.
RegistrationResult settleAlongLeastFixed(const PreparedCloud& source, const PreparedCloud& target,
                                         const RegistrationParams& params, const RegistrationResult& found) {
  const bool placed = found.status == RegistrationStatus::Ok || found.status == RegistrationStatus::NotConverged;
  if (!placed || !settles(source, target, params)) return found;
  const Eigen::Vector3d step = target.voxel * leastFixedDirection(found);
  const double limit = params.inlier_distance_in_voxels * target.voxel;
  const int reach = int(std::ceil(params.settle_reach_in_voxels));
  auto shiftedBy = [&](double steps) {
    Eigen::Matrix4d t = found.transform;
    t.topRightCorner<3, 1>() += steps * step;
    return t;
  };
  std::vector<double> cost;
  for (int k = -reach; k <= reach; ++k) {
    const Eigen::Matrix4d t = shiftedBy(k);
    cost.push_back(inViewCost(source.points, target, t, limit) + inViewCost(target.points, source, t.inverse(), limit));
  }
  const std::size_t best = std::size_t(std::min_element(cost.begin(), cost.end()) - cost.begin());
  double steps = double(best) - reach;
  if (best > 0 && best + 1 < cost.size()) {
    const double curvature = cost[best - 1] - 2 * cost[best] + cost[best + 1];
    if (curvature > 0) steps += 0.5 * (cost[best - 1] - cost[best + 1]) / curvature;
  }
  const RegistrationResult settled = movedTo(source, target, params, found, shiftedBy(steps));
  return settled.status == RegistrationStatus::Ok ? settled : found;
}

RegistrationResult registerWithoutPose(const PreparedCloud& source, const PreparedCloud& target,
                                       const RegistrationParams& params, double distance) {
  const InitialisationKind kind = params.initialisation;
  if (kind == InitialisationKind::None)
    return refine(source, target, params, {Eigen::Matrix4d::Identity(), 0, "identity"});
  if (kind == InitialisationKind::Global) return refine(source, target, params, globalStart(source, target, params, distance));
  const Start coarse = coarseStart(source, target, distance);
  if (kind == InitialisationKind::Pca) return refine(source, target, params, coarse);
  // Auto: a poor coarse guess, or a poor result from it, calls for the global alignment.
  if (coarse.overlap < params.global_below_overlap) {
    const Start global = globalStart(source, target, params, distance);
    const RegistrationResult from_global = refine(source, target, params, global.overlap > coarse.overlap ? global : coarse);
    if (from_global.status == RegistrationStatus::Ok) return from_global;
    const RegistrationResult from_coarse = refine(source, target, params, global.overlap > coarse.overlap ? coarse : global);
    return better(from_global, from_coarse) ? from_global : from_coarse;
  }
  RegistrationResult r = refine(source, target, params, coarse);
  if (r.status == RegistrationStatus::Ok && r.fitness >= params.global_below_overlap) return r;
  const RegistrationResult from_global = refine(source, target, params, globalStart(source, target, params, distance));
  return better(from_global, r) ? from_global : r;
}

}  // namespace

CloudData removeOutliers(const CloudData& data, const RegistrationParams& params) {
  if (!params.remove_outliers) return data;
  OutlierRemovalParams p = params.outliers;
  p.threads = params.threads;
  return selectPoints(data, findStatisticalOutliers(data.cloud, p).inlier);
}

const char* statusName(RegistrationStatus status) {
  switch (status) {
    case RegistrationStatus::Ok: return "ok";
    case RegistrationStatus::LowOverlap: return "low_overlap";
    case RegistrationStatus::NotConverged: return "not_converged";
    case RegistrationStatus::Failed: return "failed";
  }
  return "failed";
}

double chooseVoxel(const CloudData& target, const RegistrationParams& params) {
  if (params.voxel > 0) return params.voxel;
  const double spacing = medianPointSpacing(target.cloud);
  if (!(spacing > 0)) return 0.01;
  const double for_budget = spacing * std::sqrt(double(target.size()) / double(std::max<std::size_t>(1, params.max_model_points)));
  return std::max(params.voxel_in_spacing * spacing, for_budget);
}

PreparedCloudPtr prepareCloud(const CloudData& data, double voxel, const RegistrationParams& params,
                              const Eigen::Vector3f& viewpoint, bool seen_from_viewpoint) {
  auto prepared = std::make_shared<PreparedCloud>();
  prepared->voxel = voxel;
  prepared->color = data.fields.color;
  const CloudData reduced = reduceToVoxelCentroids(removeOutliers(data, params), VoxelParams{voxel});
  prepared->points = reduced.cloud;
  NormalParams normals;
  normals.neighbours = params.normal_neighbours;
  normals.viewpoint = viewpoint;
  normals.threads = params.threads;
  estimateNormals(prepared->points, normals);
  PlaneProjectionParams thinning;
  thinning.neighbours = params.normal_neighbours;
  thinning.passes = params.surface_projection_passes;
  thinning.threads = params.threads;
  projectOntoLocalPlanes(prepared->points, thinning);
  prepared->index = std::make_unique<KnnIndex>(prepared->points, params.threads);
  if (params.reject_border_matches || seen_from_viewpoint) {
    BoundaryParams border;
    border.neighbours = params.normal_neighbours;
    border.threads = params.threads;
    prepared->border = findBoundaryPoints(prepared->points, border);
  }
  if (seen_from_viewpoint)
    prepared->sight = std::make_unique<LineOfSight>(prepared->points, std::vector<std::uint64_t>(prepared->points.size(), 1),
                                                    std::vector<Viewpoint>{{viewpoint.cast<double>(), 1}},
                                                    params.seen_through_tolerance_in_voxels * voxel);
  prepared->data = selectDataPoints(*prepared->index, params);
  const double coarse_voxel =
      voxel * std::max(1.0, std::sqrt(double(prepared->points.size()) / double(std::max<std::size_t>(1, params.global_points))));
  prepared->coarse = reduceToVoxelCentroids(fromCloud(prepared->points), VoxelParams{coarse_voxel}).cloud;
  prepared->coarse_spacing = medianPointSpacing(prepared->coarse);
  return prepared;
}

double seenThroughAt(const PreparedCloud& source, const PreparedCloud& target, const Eigen::Matrix4d& source_to_target) {
  if (!source.sight || !target.sight) return 0;
  return seenThrough(source, target, source_to_target);
}

double overlapAt(const PreparedCloud& source, const PreparedCloud& target, const Eigen::Matrix4d& source_to_target,
                 const RegistrationParams& params) {
  return overlapOf(source, target, source_to_target, params.inlier_distance_in_voxels * target.voxel);
}

RegistrationResult registerPrepared(const PreparedCloud& source, const PreparedCloud& target,
                                    const RegistrationParams& params, const std::optional<Eigen::Matrix4d>& initial) {
  const auto begin = Clock::now();
  RegistrationResult r;
  if (source.points.size() < 10 || target.points.size() < 10) {
    r.voxel = target.voxel;
    r.initialisation = initial ? "given" : "identity";
  } else {
    const double distance = params.inlier_distance_in_voxels * target.voxel;
    r = settleAlongLeastFixed(source, target, params,
                              reconsiderSlide(source, target, params, distance,
                                              initial ? refine(source, target, params, {*initial, 0, "given"})
                                                      : registerWithoutPose(source, target, params, distance)));
  }
  r.seconds = std::chrono::duration<double>(Clock::now() - begin).count();
  return r;
}

RegistrationResult registerClouds(const CloudData& source, const CloudData& target, const RegistrationParams& params,
                                  const std::optional<Eigen::Matrix4d>& initial, bool in_sensor_frames) {
  const auto begin = Clock::now();
  const double voxel = chooseVoxel(target, params);
  const PreparedCloudPtr t = prepareCloud(target, voxel, params, Eigen::Vector3f::Zero(), in_sensor_frames);
  const PreparedCloudPtr s = prepareCloud(source, voxel, params, Eigen::Vector3f::Zero(), in_sensor_frames);
  RegistrationResult r = registerPrepared(*s, *t, params, initial);
  r.seconds = std::chrono::duration<double>(Clock::now() - begin).count();
  return r;
}

}  // namespace kitchenmap
