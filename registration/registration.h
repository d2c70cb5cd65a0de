#pragma once
// Pairwise registration as the paper's steps 1-6: outlier removal, initial guess (given, or PCA,
// or feature-based global alignment), normals and curvature, model reduction by voxel clusters
// (then thinned onto their local planes), selection of the source's feature points plus an even
// subset, then RnDICP, then a search for a slide along the least fixed direction that the
// sensors' views contradict less, and a settling along it where both views agree best. Every
// policy is chosen by name in RegistrationParams.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "core/cloud.h"
#include "core/outlier_removal.h"
#include "registration/global_alignment.h"
#include "registration/icp.h"

namespace kitchenmap {

enum class RegistrationStatus { Ok, LowOverlap, NotConverged, Failed };
// "ok", "low_overlap", "not_converged", "failed" (formats.md section 3).
const char* statusName(RegistrationStatus status);

enum class CorrespondenceKind { Point, Feature };                 // "3d", "nd"
enum class RejectionKind { None, Distance, Statistical };         // "none", "distance", "statistical"
enum class EstimatorKind { Svd, PointToPlane, RobustPointToPlane };  // "svd", "point-to-plane", "robust"
enum class InitialisationKind { Auto, Pca, Global, None };        // "auto", "pca", "global", "none"

struct RegistrationParams {
  // Step 1.
  bool remove_outliers = true;
  OutlierRemovalParams outliers{30, 2.0, 0};
  // Step 4: the model (and the source) reduced to voxel centroids. The voxel is the resolution
  // every other distance is measured in.
  double voxel = 0;                    // metres; 0: from the target's point spacing, see below
  double voxel_in_spacing = 1.5;       // auto voxel: this many median point spacings ...
  std::size_t max_model_points = 20000;  // ... or larger, so that the model has about this many
  // Step 3.
  int normal_neighbours = 15;
  // Then each reduced point is moved onto the plane of its normal_neighbours (this many passes,
  // core/plane_projection.h). Range noise makes a surface as thick as the voxel; nearest
  // neighbours within two such bands hold on to each other wherever the bands overlap, so ICP
  // barely pulls them together and stops centimetres off, far along the sensors' rays
  // (docs/benchmarks.md, registration). The normals and curvature stay those of the points as
  // reduced.
  int surface_projection_passes = 3;
  // Step 5: feature points (curvature above mu + d_F sigma) plus an even subset.
  double feature_stddev = 1.0;         // d_F
  std::size_t data_points = 3000;      // about this many source points drive the iteration
  double max_feature_share = 0.5;      // at most this share of them are feature points
  // Step 6: the policies and their parameters.
  CorrespondenceKind correspondence = CorrespondenceKind::Feature;
  double color_weight_in_voxels = 2.0;     // per CIELAB unit (~ a just-noticeable difference), when both have colour
  double normal_weight_in_voxels = 1.0;    // per unit of normal difference
  double curvature_weight_in_voxels = 3.0; // per unit of curvature
  RejectionKind rejection = RejectionKind::Statistical;
  bool reject_border_matches = false;      // before that, drop matches onto the model's boundary points: unbiased
                                           // from a good start, but the pull they exert is often all that
                                           // corrects a start off along a featureless row (docs/benchmarks.md);
                                           // dropped anyway where the pose settles along the row afterwards
  double max_distance_in_voxels = 5;       // the distance rejector's limit
  EstimatorKind estimator = EstimatorKind::PointToPlane;
  RobustLoss loss = RobustLoss::Huber;
  double loss_scale_in_voxels = 1;
  int max_iterations = 100;
  double rotation_epsilon = 1e-5;              // radians: converged once a step rotates less ...
  double translation_epsilon_in_voxels = 1e-3; // ... and moves less (or the transforms cycle)
  // Step 2 when no initial transform is given.
  InitialisationKind initialisation = InitialisationKind::Auto;
  double global_below_overlap = 0.5;   // auto: global alignment when the best coarse guess overlaps less
  std::size_t global_points = 2500;    // the clouds are reduced to about this many for descriptors
  GlobalAlignmentParams global;
  // After ICP (from any start): a slide along the direction it fixes least (a row of like
  // fronts) is searched for. Each shifted pose is scored by its overlap less
  // seen_through_weight times the share of points it puts where the other sensor saw beyond
  // them by more than seen_through_tolerance (both ways). Only for clouds seen from a known
  // sensor origin (prepareCloud), as a session's scans are.
  double slide_search_share = 0.5;     // shifts up to this share of the source's extent each way; 0: no search
  double min_slide_in_voxels = 2;      // nearer shifts are left to ICP
  double seen_through_weight = 50;
  double seen_through_tolerance_in_voxels = 3;
  double min_seen_through_drop = 0.005;  // a shift replaces ICP's pose where its share seen through is this much smaller
  // Then, for the same clouds, the pose settles along that direction where the points each sensor
  // saw of the other lie nearest to it: ICP's border matches and the overlap both pull a scan
  // towards more overlap, a figure over the points in view does not (docs/benchmarks.md).
  double settle_reach_in_voxels = 4;     // searched this far each way, a voxel at a time; 0: no settling
  // The result's figures and status.
  double inlier_distance_in_voxels = 2;  // fitness: share of source points with a model point this close
  double min_fitness = 0.3;              // below: status low_overlap
  std::uint64_t seed = 1;
  int threads = 0;
};

struct RegistrationResult {
  Eigen::Matrix4d transform = Eigen::Matrix4d::Identity();  // source -> target
  RegistrationStatus status = RegistrationStatus::Failed;
  double fitness = 0;      // share of (reduced) source points with a target point within inlier_distance
  double rmse = 0;         // metres, RMS distance of those
  int iterations = 0;
  double seconds = 0;
  double voxel = 0;        // metres, the resolution used
  double inlier_distance = 0;
  std::string initialisation;  // which start won: "given", "identity", "pca", "global"
  // How well each direction of the transform is fixed: the point-to-plane Hessian of the fitting
  // points over the squared rmse, for a small motion (rotation w, translation v) of the source.
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();
};

// One cloud after steps 1, 3, 4 and 5, ready to be either side of a registration. Immutable;
// shared because a session's scans are registered against several neighbours.
struct PreparedCloud;
using PreparedCloudPtr = std::shared_ptr<const PreparedCloud>;

// Step 1: statistical outlier removal with params.outliers (none when remove_outliers is off).
CloudData removeOutliers(const CloudData& data, const RegistrationParams& params);

// The voxel for registering onto `target` (params.voxel, or the automatic choice).
double chooseVoxel(const CloudData& target, const RegistrationParams& params);
// `viewpoint`: where the normals are oriented to. `seen_from_viewpoint`: the cloud is one view
// of a sensor there (a scan in its sensor frame, formats.md section 1); only then can the slide
// search tell what the sensor saw through.
PreparedCloudPtr prepareCloud(const CloudData& data, double voxel, const RegistrationParams& params,
                              const Eigen::Vector3f& viewpoint = Eigen::Vector3f::Zero(), bool seen_from_viewpoint = false);

// The share of the source's reduced points that, moved by `source_to_target`, have a target
// point within the inlier distance: a cheap test of whether registering is worth it.
double overlapAt(const PreparedCloud& source, const PreparedCloud& target, const Eigen::Matrix4d& source_to_target,
                 const RegistrationParams& params);

// The share of the source's points, moved by `source_to_target`, that lie where the target's
// sensor saw beyond them, plus the same of the target's points in the source's view (0 unless
// both were prepared as seen from their viewpoints).
double seenThroughAt(const PreparedCloud& source, const PreparedCloud& target, const Eigen::Matrix4d& source_to_target);

RegistrationResult registerPrepared(const PreparedCloud& source, const PreparedCloud& target,
                                    const RegistrationParams& params,
                                    const std::optional<Eigen::Matrix4d>& initial = std::nullopt);

// Steps 1-6 on two clouds as read; `in_sensor_frames`: each is a scan in its sensor's frame.
RegistrationResult registerClouds(const CloudData& source, const CloudData& target, const RegistrationParams& params,
                                  const std::optional<Eigen::Matrix4d>& initial = std::nullopt, bool in_sensor_frames = false);

}  // namespace kitchenmap
