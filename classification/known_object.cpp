#include "classification/known_object.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "core/errors.h"
#include "core/knn.h"
#include "core/normals.h"
#include "core/random.h"
#include "registration/registration.h"

namespace kitchenmap {
namespace {

struct Residuals {
  std::vector<Eigen::Vector2d> matched;  // (normal offset, tangential offset) of matched points
  std::size_t points = 0;                // matched and unmatched
};

Eigen::Vector3d centroidOf(const Cloud& cloud) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Point& p : cloud) sum += p.getVector3fMap().cast<double>();
  return sum / double(std::max<std::size_t>(1, cloud.size()));
}

double lowestZ(const Cloud& cloud) {
  float z = cloud[0].z;
  for (const Point& p : cloud) z = std::min(z, p.z);
  return z;
}

// The start turned by `yaw` about the vertical: centroids over each other in x and y, and bottoms
// at one height (an upright object's lowest points are where it stands).
Eigen::Matrix4d yawStart(const Cloud& observation, const Cloud& model, double yaw) {
  const Eigen::Vector3d from = centroidOf(observation), to = centroidOf(model);
  Eigen::Affine3d t = Eigen::Translation3d(to.x(), to.y(), lowestZ(model)) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                      Eigen::Translation3d(-from.x(), -from.y(), -lowestZ(observation));
  return t.matrix();
}

// Each observation point, moved onto the model, against its nearest model point.
Residuals residualsOf(const Cloud& observation, const Eigen::Matrix4d& to_model, const KnnIndex& model, double match_distance) {
  Residuals r;
  r.points = observation.size();
  const Eigen::Matrix3f rotation = to_model.topLeftCorner<3, 3>().cast<float>();
  const Eigen::Vector3f translation = to_model.topRightCorner<3, 1>().cast<float>();
  std::uint32_t nearest = 0;
  float sq = 0;
  for (const Point& p : observation) {
    const Eigen::Vector3f q = rotation * p.getVector3fMap() + translation;
    if (model.nearest(q, 1, &nearest, &sq) == 0 || std::sqrt(sq) > match_distance) continue;
    const Point& m = model.cloud()[nearest];
    const Eigen::Vector3d d = (q - m.getVector3fMap()).cast<double>(), n = m.getNormalVector3fMap().cast<double>();
    const double along = n.allFinite() ? n.dot(d) : 0.0;
    r.matched.emplace_back(along, (d - along * n).norm());
  }
  return r;
}

// The mean over all points of the capped squared Mahalanobis distances (unmatched points: the cap).
double scoreOf(const Residuals& r, const KnownObject& object, double cap) {
  const Eigen::Matrix2d inverse = object.residual_covariance.inverse();
  double sum = cap * double(r.points - r.matched.size());
  for (const Eigen::Vector2d& x : r.matched) {
    const Eigen::Vector2d c = x - object.residual_mean;
    sum += std::min(cap, c.dot(inverse * c));
  }
  return r.points ? sum / double(r.points) : cap;
}

// The view moved as a robot would meet it: turned about the vertical and shifted on the table.
Cloud displaced(Cloud view, Random& random) {
  const Eigen::Affine3f t = Eigen::Translation3f(float(0.2 * random.uniform() - 0.1), float(0.2 * random.uniform() - 0.1), 0.3f) *
                            Eigen::AngleAxisf(float(2 * M_PI * random.uniform()), Eigen::Vector3f::UnitZ());
  for (Point& p : view) p.getVector3fMap() = t * p.getVector3fMap();
  return view;
}

void fitResidualStatistics(const std::vector<Residuals>& views, KnownObject& object) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  std::size_t n = 0;
  for (const Residuals& r : views)
    for (const Eigen::Vector2d& x : r.matched) sum += x, ++n;
  if (n < 3) throw InputError("known object", "its own views did not register onto it (" + std::to_string(n) + " matched points)");
  object.residual_mean = sum / double(n);
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const Residuals& r : views)
    for (const Eigen::Vector2d& x : r.matched) cov += (x - object.residual_mean) * (x - object.residual_mean).transpose();
  // A floor of (0.1 mm)^2 keeps noise-free samples from making every offset infinitely unlikely.
  object.residual_covariance = cov / double(n - 1) + 1e-8 * Eigen::Matrix2d::Identity();
}

}  // namespace

// The model's samples (a copy the index points into), their index for the residuals, and the
// same prepared for registration: built once per known object.
struct KnownObjectSearch {
  Cloud model;
  KnnIndex index;
  RegistrationParams params;
  double voxel = 0;
  PreparedCloudPtr prepared;

  KnownObjectSearch(const Cloud& samples, const KnownObjectParams& p) : model(samples), index(model, 1) {
    params.seed = p.seed;
    params.threads = 1;
    const CloudData data = fromCloud(model);
    voxel = chooseVoxel(data, params);
    // Normals turned outwards, towards a viewpoint far above the object.
    prepared = prepareCloud(data, voxel, params, centroidOf(model).cast<float>() + Eigen::Vector3f(0, 0, 10));
  }
};

namespace {

// The best of the registrations from the yaw starts: the largest fitness, then the smallest rmse.
Eigen::Matrix4d registerToModel(const Cloud& observation, const KnownObjectSearch& target, const KnownObjectParams& p) {
  const PreparedCloudPtr prepared_observation = prepareCloud(fromCloud(observation), target.voxel, target.params);
  RegistrationResult best;
  best.fitness = -1;
  for (int k = 0; k < std::max(1, p.yaw_starts); ++k) {
    const double yaw = 2 * M_PI * k / std::max(1, p.yaw_starts);
    const RegistrationResult r = registerPrepared(*prepared_observation, *target.prepared, target.params, yawStart(observation, target.model, yaw));
    if (r.status == RegistrationStatus::Failed) continue;
    if (r.fitness > best.fitness + 1e-9 || (std::abs(r.fitness - best.fitness) <= 1e-9 && r.rmse < best.rmse)) best = r;
  }
  return best.fitness < 0 ? yawStart(observation, target.model, 0) : best.transform;
}

}  // namespace

KnownObject learnKnownObject(const sim::TriangleMesh& mesh, const KnownObjectParams& params) {
  KnownObject object;
  Random random(params.seed, 0);
  object.model = sampleSurface(mesh, params.model_step, 0.0, random);
  if (object.model.size() < 10) throw InputError("known object", "the mesh is too small to sample at the model step");
  NormalParams normals;
  normals.neighbours = 20;
  normals.threads = 1;
  estimateNormals(object.model, normals);
  object.search = std::make_shared<const KnownObjectSearch>(object.model, params);
  const KnownObjectSearch& search = *object.search;
  std::vector<Residuals> views;
  for (int v = 0; v < params.training_views; ++v) {
    Random view_random(params.seed, std::uint64_t(v) + 1);
    const Cloud view = displaced(partialView(mesh, params.view, view_random), view_random);
    if (view.size() < 10) continue;
    views.push_back(residualsOf(view, registerToModel(view, search, params), search.index, params.match_distance));
  }
  fitResidualStatistics(views, object);
  std::vector<double> scores;
  for (const Residuals& r : views) scores.push_back(scoreOf(r, object, params.distance_cap));
  double mean = 0, var = 0;
  for (double s : scores) mean += s;
  mean /= double(scores.size());
  for (double s : scores) var += (s - mean) * (s - mean);
  object.score_mean = mean;
  object.score_stddev = scores.size() > 1 ? std::sqrt(var / double(scores.size() - 1)) : 0.0;
  object.threshold = mean + params.threshold_sigmas * object.score_stddev;
  return object;
}

ObservationTest testObservation(const KnownObject& object, const Cloud& observation, const KnownObjectParams& params) {
  if (observation.size() < 10) throw InputError("observation", "fewer than 10 points: nothing to compare");
  ObservationTest t;
  const std::shared_ptr<const KnownObjectSearch> search =
      object.search ? object.search : std::make_shared<const KnownObjectSearch>(object.model, params);
  t.observation_to_model = registerToModel(observation, *search, params);
  const Residuals r = residualsOf(observation, t.observation_to_model, search->index, params.match_distance);
  t.score = scoreOf(r, object, params.distance_cap);
  t.threshold = object.threshold;
  t.matched_share = double(r.matched.size()) / double(r.points);
  t.same_object = t.score <= t.threshold;
  return t;
}

}  // namespace kitchenmap
