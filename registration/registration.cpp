#include "registration/registration.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include "core/features.h"
#include "core/knn.h"
#include "core/normals.h"
#include "core/plane_projection.h"
#include "core/pca_alignment.h"
#include "core/voxel_reduction.h"

namespace kitchenmap {

struct PreparedCloud {
  Cloud points;    // voxel centroids with normals and curvature
  Cloud data;      // the feature points plus an even subset: what drives the iteration
  Cloud coarse;    // a coarser reduction for the global alignment's descriptors
  std::vector<bool> border;  // of `points`, where the sensor's view of the surface ends; only with reject_border_matches
  double voxel = 0;
  double coarse_spacing = 0;        // median point spacing of `coarse`
  bool color = false;
  std::unique_ptr<KnnIndex> index;  // over `points`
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

IcpComponents makeComponents(const RegistrationParams& params, const PreparedCloud& target, bool color) {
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
  if (params.reject_border_matches) c.rejector = makeBorderRejection(target.border, std::move(c.rejector));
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

double overlapOf(const PreparedCloud& source, const PreparedCloud& target, const Eigen::Matrix4d& t, double distance) {
  return overlapShare(source.points, t, *target.index, distance, 2000);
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

RegistrationResult refine(const PreparedCloud& source, const PreparedCloud& target, const RegistrationParams& params,
                          const Start& start) {
  const double voxel = target.voxel;
  IcpParams icp;
  icp.max_iterations = params.max_iterations;
  icp.rotation_epsilon = params.rotation_epsilon;
  icp.translation_epsilon = params.translation_epsilon_in_voxels * voxel;
  const IcpState state = match(target.points, source.data, makeComponents(params, target, source.color && target.color),
                               icp, Eigen::Isometry3d(start.transform));
  RegistrationResult r;
  r.transform = state.transform.matrix();
  r.iterations = state.iterations;
  r.voxel = voxel;
  r.inlier_distance = params.inlier_distance_in_voxels * voxel;
  r.initialisation = start.name;
  const Fit fit = measureFit(source, target, r.transform, r.inlier_distance);
  r.fitness = fit.fitness;
  r.rmse = fit.rmse;
  // Least-squares information: the Hessian over the noise variance (at least a quarter voxel).
  const double sigma = std::max(fit.rmse, 0.25 * voxel);
  r.information = fit.hessian / (sigma * sigma);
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
                              const Eigen::Vector3f& viewpoint) {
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
  if (params.reject_border_matches) {
    BoundaryParams border;
    border.neighbours = params.normal_neighbours;
    border.threads = params.threads;
    prepared->border = findBoundaryPoints(prepared->points, border);
  }
  prepared->data = selectDataPoints(*prepared->index, params);
  const double coarse_voxel =
      voxel * std::max(1.0, std::sqrt(double(prepared->points.size()) / double(std::max<std::size_t>(1, params.global_points))));
  prepared->coarse = reduceToVoxelCentroids(fromCloud(prepared->points), VoxelParams{coarse_voxel}).cloud;
  prepared->coarse_spacing = medianPointSpacing(prepared->coarse);
  return prepared;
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
  } else if (initial) {
    r = refine(source, target, params, {*initial, 0, "given"});
  } else {
    r = registerWithoutPose(source, target, params, params.inlier_distance_in_voxels * target.voxel);
  }
  r.seconds = std::chrono::duration<double>(Clock::now() - begin).count();
  return r;
}

RegistrationResult registerClouds(const CloudData& source, const CloudData& target, const RegistrationParams& params,
                                  const std::optional<Eigen::Matrix4d>& initial) {
  const auto begin = Clock::now();
  const double voxel = chooseVoxel(target, params);
  const PreparedCloudPtr t = prepareCloud(target, voxel, params);
  const PreparedCloudPtr s = prepareCloud(source, voxel, params);
  RegistrationResult r = registerPrepared(*s, *t, params, initial);
  r.seconds = std::chrono::duration<double>(Clock::now() - begin).count();
  return r;
}

}  // namespace kitchenmap
