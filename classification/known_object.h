#pragma once
// Is a new observation one of the objects already in the library? (Rusu et al., section V: an
// object seen again is registered to its model, and the Mahalanobis distance of the residuals
// tells whether it fits.) A known object is its mesh's surface sampled densely plus the
// statistics of the residuals that views of that very object leave after registration: the
// sensor's noise along the surface normal and the sampling's offsets across it. An observation
// is registered to the model from several turns about the vertical (objects stand upright); each
// of its points' residual (normal offset, tangential offset) gets a squared Mahalanobis distance
// under those statistics, capped (points without a model point near count as the cap), and the
// mean over the points is the observation's score. It is the same object when the score is
// within `threshold_sigmas` standard deviations of the scores of the object's own training views.
#include <cstdint>
#include <memory>

#include <Eigen/Core>

#include "classification/mesh_sampling.h"
#include "core/cloud.h"
#include "simulation/mesh.h"

namespace kitchenmap {

struct KnownObjectParams {
  double model_step = 0.002;        // metres between the model's surface samples
  int training_views = 16;          // partial views of the model that set the residual statistics
  ViewParams view{1.0, 10, 70, 0.004, 0.001};  // those views' sensor (range noise 1 mm)
  int yaw_starts = 8;               // registration starts, turned evenly about the vertical
  double match_distance = 0.01;     // metres: a point with no model point this close is unmatched
  double distance_cap = 13.8;       // squared Mahalanobis distance cap (chi-square, 2 dof, 0.999)
  double threshold_sigmas = 3.0;    // accept scores up to mean + this many sd of the training views'
  std::uint64_t seed = 1;
};

struct KnownObjectSearch;            // the samples indexed and prepared for registration (internal)

struct KnownObject {
  Cloud model;                      // the surface samples, z up, metres, with normals
  Eigen::Vector2d residual_mean = Eigen::Vector2d::Zero();  // (normal, tangential) offset, metres
  Eigen::Matrix2d residual_covariance = Eigen::Matrix2d::Identity();
  double score_mean = 0, score_stddev = 0;  // of the training views' scores
  double threshold = 0;             // scores up to this are the same object
  std::shared_ptr<const KnownObjectSearch> search;  // set by learnKnownObject, shared by every test
};

struct ObservationTest {
  bool same_object = false;
  double score = 0;                 // mean capped squared Mahalanobis distance of the residuals
  double threshold = 0;
  double matched_share = 0;         // points with a model point within match_distance
  Eigen::Matrix4d observation_to_model = Eigen::Matrix4d::Identity();
};

// The known object of `mesh` (upright, metres). InputError when the mesh is too small to sample.
KnownObject learnKnownObject(const sim::TriangleMesh& mesh, const KnownObjectParams& params);

// `observation`: the object's points, upright (z up) in metres, in any position and heading.
// InputError when it has fewer than 10 points.
ObservationTest testObservation(const KnownObject& object, const Cloud& observation, const KnownObjectParams& params);

}  // namespace kitchenmap
