#pragma once
// Analytic surfaces with known geometry, sampled with controlled noise and outliers: ground truth
// for measuring resampling and normal estimation (distance of any point to the true surface).
#include <cstddef>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "core/cloud.h"
#include "core/random.h"

namespace kitchenmap {

class AnalyticSurface {
 public:
  virtual ~AnalyticSurface() = default;
  virtual std::string name() const = 0;
  virtual double area() const = 0;
  // A point uniformly distributed over the surface, with its unit normal.
  virtual void sample(Random& random, Eigen::Vector3d& point, Eigen::Vector3d& normal) const = 0;
  // Unsigned distance from p to the surface (the patch, including its rim).
  virtual double distance(const Eigen::Vector3d& p) const = 0;
};

// A square patch of the plane z = 0, side `side`, centred at the origin.
std::unique_ptr<AnalyticSurface> makePlanePatch(double side);
// A sphere of radius `radius` at the origin.
std::unique_ptr<AnalyticSurface> makeSphere(double radius);
// An open cylinder around z, radius `radius`, from z = 0 to z = `height`.
std::unique_ptr<AnalyticSurface> makeCylinder(double radius, double height);

struct SurfaceSampling {
  double spacing = 0.002;          // metres: mean distance between samples (sets the count)
  double noise_stddev = 0.001;     // metres: Gaussian noise along the normal
  double sparse_outliers = 0.0;    // share of extra points uniform in the bounding box (+5 cm)
  double clustered_outliers = 0.0; // share of extra points in small dense clusters off the surface
  double cluster_offset = 0.004;   // metres: how far the clusters sit off the surface
  double cluster_radius = 0.003;   // metres: cluster size
  int holes = 0;                   // circular holes cut into the surface samples
  double hole_diameter = 0.025;    // metres
  unsigned seed = 1;
};

struct SampledSurface {
  Cloud cloud;                       // the input to test a method on; normal_x/y/z: the true normal of the
                                     // surface sample each point comes from (NaN for sparse outliers)
  std::size_t surface_points = 0;    // the first points are surface samples, then outliers
  std::vector<Eigen::Vector3d> hole_centres;
};

SampledSurface sampleSurface(const AnalyticSurface& surface, const SurfaceSampling& s);

// Evenly spread reference points on the surface (about one per spacing^2), for coverage.
std::vector<Eigen::Vector3d> referencePoints(const AnalyticSurface& surface, double spacing, unsigned seed);

struct SurfaceError {
  double rms = 0;        // metres: RMS distance of the points to the true surface
  double p95 = 0;        // metres: 95th percentile of that distance
  double coverage = 0;   // share of the reference points with a point within the coverage distance
};

// How well `points` lie on and cover `surface`.
SurfaceError measureAgainst(const AnalyticSurface& surface, const Cloud& points, const std::vector<Eigen::Vector3d>& reference,
                            double coverage_distance);

}  // namespace kitchenmap
