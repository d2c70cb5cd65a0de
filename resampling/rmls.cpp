#include "resampling/rmls.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_set>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "core/errors.h"
#include "core/features.h"
#include "core/knn.h"
#include "core/outlier_removal.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "core/weighted_ransac.h"
#include "core/statistics.h"

namespace kitchenmap {
namespace {

// Coordinates normalised by the bounding-box diagonal: p' = (p - min) / scale.
struct Normalisation {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  double scale = 1;
  Eigen::Vector3d toUnit(const Eigen::Vector3d& p) const { return (p - min) / scale; }
  Eigen::Vector3d toWorld(const Eigen::Vector3d& p) const { return p * scale + min; }
};

Normalisation normalisationOf(const Cloud& cloud) {
  Eigen::Vector3d lo = cloud[0].getVector3fMap().cast<double>(), hi = lo;
  for (const Point& p : cloud) {
    lo = lo.cwiseMin(p.getVector3fMap().cast<double>());
    hi = hi.cwiseMax(p.getVector3fMap().cast<double>());
  }
  return {lo, std::max((hi - lo).norm(), 1e-9)};
}

// Grid cells of the normalised coordinates, packed into one key (21 bits an axis).
using CellKey = std::uint64_t;
constexpr std::int64_t kCellLimit = (1 << 21) - 2;

Eigen::Array3i cellOf(const Eigen::Vector3d& p, double step) {
  return (p / step).array().floor().cast<int>();
}
CellKey keyOf(const Eigen::Array3i& c) {
  return (CellKey(c.x() + 1) << 42) | (CellKey(c.y() + 1) << 21) | CellKey(c.z() + 1);
}
Eigen::Array3i cellOfKey(CellKey k) {
  return {int((k >> 42) & 0x1FFFFF) - 1, int((k >> 21) & 0x1FFFFF) - 1, int(k & 0x1FFFFF) - 1};
}

struct Settings {  // the parameters in normalised units
  double step, radius, hole_radius, h, bandwidth, plain_bandwidth, inlier_distance, max_move;
  std::size_t min_support;
  int robust_iterations;
  double tukey_cutoff, clean_outside_share, clean_residual_share, consistency;
  double typical_band = 0;  // the median WRANSAC band over a sample of guesses (0: unknown)
  int order;
  double hole_angle_gap;
  WeightedRansacParams ransac;
  double min_neighbours_per_area = 0;  // fewer neighbours within r than this times r^2: a clump of outliers
  bool normals;
  Eigen::Vector3d viewpoint;
};

struct Projection {
  bool ok = false;
  Eigen::Vector3d point, normal;
  Eigen::Vector3d side = Eigen::Vector3d::Zero();  // the input normals' orientation it was fitted to (zero: any)
  double curvature = 0;
  Eigen::Vector3d rgb = Eigen::Vector3d::Zero();
};

// The weighted polynomial of heights over the plane, evaluated with its gradient at (u0, v0).
struct HeightFit {
  bool ok = false;
  double height = 0, du = 0, dv = 0;
  double error = 0;  // standard error of `height`, when asked for
  double share_beyond = 1;  // share of the weight with residuals beyond the limit asked for (1: not asked)
};

// Weighted least squares of w over the polynomial basis of (u, v), made robust by iteratively
// reweighting with Tukey's biweight on the residuals (scale from their median absolute
// deviation): points of an outlier cluster that lie within the plane's inlier band still lose
// their pull, while noise on the surface keeps most of its weight.
class HeightPolynomial {
 public:
  HeightPolynomial(int order, double scale, double cutoff_in_sigmas)
      : terms_(order == 2 ? 6 : order == 1 ? 3 : 1), scale_(scale), cutoff_(cutoff_in_sigmas) {}

  // With `with_error`, also the standard error of the height and the share of the weight whose
  // residuals exceed `beyond` (when positive).
  HeightFit fit(const std::vector<Eigen::Vector3d>& uvw, const std::vector<double>& w, int robust_iterations, double u0,
                double v0, bool with_error, double beyond) {
    robust_.assign(w.begin(), w.end());
    Eigen::VectorXd c = solve(uvw, robust_);
    for (int it = 0; it < robust_iterations && c.allFinite(); ++it) {
      const double sigma = residualScale(uvw, c);
      if (!(sigma > 0)) break;
      const double cutoff = cutoff_ * sigma;
      for (std::size_t j = 0; j < uvw.size(); ++j) {
        const double x = residuals_[j] / cutoff;
        robust_[j] = x < 1 ? w[j] * (1 - x * x) * (1 - x * x) : 0.0;
      }
      c = solve(uvw, robust_);
    }
    if (!c.allFinite()) return {};
    HeightFit f = evaluate(c, u0, v0);
    if (with_error) {
      f.error = residualScale(uvw, c) * spreadAt(uvw, u0, v0);
      if (beyond > 0) f.share_beyond = shareBeyond(beyond);
    }
    f.ok = std::isfinite(f.error);
    return f;
  }

 private:
  // u and v in units of the neighbourhood size keep the normal equations well conditioned.
  void basis(double u, double v) {
    u /= scale_, v /= scale_;
    row_.setZero();
    row_[0] = 1;
    if (terms_ >= 3) row_[1] = u, row_[2] = v;
    if (terms_ == 6) row_[3] = u * u, row_[4] = u * v, row_[5] = v * v;
  }

  // Fixed-size 6x6 normal equations A c = b (unused terms stay zero), solved over the used block.
  Eigen::VectorXd solve(const std::vector<Eigen::Vector3d>& uvw, const std::vector<double>& w) {
    ata_.setZero();
    Eigen::Matrix<double, 6, 1> atb = Eigen::Matrix<double, 6, 1>::Zero();
    for (std::size_t j = 0; j < uvw.size(); ++j) {
      basis(uvw[j].x(), uvw[j].y());
      ata_.noalias() += w[j] * row_ * row_.transpose();
      atb.noalias() += w[j] * uvw[j].z() * row_;
    }
    return ata_.topLeftCorner(terms_, terms_).ldlt().solve(atb.head(terms_));
  }

  // The share of the last solve's weight whose residuals (as residualScale left them) exceed `limit`.
  double shareBeyond(double limit) const {
    double beyond = 0, total = 0;
    for (std::size_t j = 0; j < residuals_.size(); ++j) {
      total += robust_[j];
      if (residuals_[j] > limit) beyond += robust_[j];
    }
    return total > 0 ? beyond / total : 1.0;
  }

  // 1.4826 x the median absolute residual of coefficients c; the residuals stay in residuals_.
  double residualScale(const std::vector<Eigen::Vector3d>& uvw, const Eigen::VectorXd& c) {
    residuals_.resize(uvw.size());
    for (std::size_t j = 0; j < uvw.size(); ++j) residuals_[j] = std::abs(uvw[j].z() - evaluate(c, uvw[j].x(), uvw[j].y()).height);
    return robustSigma(residuals_);
  }

  // The height at (u0, v0) is x0' A^-1 X' W z: with independent noise of unit variance its
  // variance is x0' A^-1 (X' W^2 X) A^-1 x0, for the weights of the last solve; the standard
  // error is its root times the noise (the residuals' robust spread).
  double spreadAt(const std::vector<Eigen::Vector3d>& uvw, double u0, double v0) {
    Eigen::Matrix<double, 6, 6> atwwa = Eigen::Matrix<double, 6, 6>::Zero();
    for (std::size_t j = 0; j < uvw.size(); ++j) {
      basis(uvw[j].x(), uvw[j].y());
      atwwa.noalias() += robust_[j] * robust_[j] * row_ * row_.transpose();
    }
    basis(u0, v0);
    const Eigen::VectorXd y = ata_.topLeftCorner(terms_, terms_).ldlt().solve(row_.head(terms_));
    return std::sqrt(std::max(0.0, y.dot(atwwa.topLeftCorner(terms_, terms_) * y)));
  }

  HeightFit evaluate(const Eigen::VectorXd& c, double u0, double v0) const {
    const double u = u0 / scale_, v = v0 / scale_;
    HeightFit f;
    f.height = c[0];
    if (terms_ >= 3) f.height += c[1] * u + c[2] * v, f.du = c[1] / scale_, f.dv = c[2] / scale_;
    if (terms_ == 6) {
      f.height += c[3] * u * u + c[4] * u * v + c[5] * v * v;
      f.du += (2 * c[3] * u + c[4] * v) / scale_;
      f.dv += (c[4] * u + 2 * c[5] * v) / scale_;
    }
    return f;
  }

  int terms_;
  double scale_, cutoff_;
  Eigen::Matrix<double, 6, 1> row_;
  Eigen::Matrix<double, 6, 6> ata_;
  std::vector<double> robust_, residuals_;
};

// A local reference plane: its normal, two axes along it, and a point on it (all relative to the
// guess, which lies at u0, v0 in the plane's coordinates).
struct Frame {
  Eigen::Vector3d n, e1, e2, origin;
  Frame(const Eigen::Vector3d& normal, const Eigen::Vector3d& on_plane)
      : n(normal), e1(normal.unitOrthogonal()), e2(normal.cross(e1)), origin(on_plane) {}
  double u0() const { return -origin.dot(e1); }
  double v0() const { return -origin.dot(e2); }
};

// A height polynomial over a local plane fitted to some of the neighbours: the guess moved onto
// it (relative to the guess) with the polynomial's normal, and the neighbours' weighted mean
// colour and input normal.
struct SurfaceFit {
  HeightFit heights;
  Eigen::Vector3d point = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d rgb = Eigen::Vector3d::Zero(), input_normal = Eigen::Vector3d::Zero();
};

// Plain MLS fits the neighbours within this many WRANSAC bands of the plane: far beyond the
// noise, so only gross outliers are left out.
constexpr double kPlainBands = 3.0;

// A point with less than this share of the typical number of neighbours around it is isolated
// (at 2 mm spacing and radius h / 2 the typical count is 4, itself included: a point alone is at
// 0.25). Typical is the upper quartile around it (near a border most points have fewer
// neighbours), taken locally as a scan's density falls with range.
constexpr float kIsolatedDensity = 0.3f;

// Input normals within this angle (45 degrees) of a fill candidate's normal face along its
// surface; those more than 72 degrees off belong to walls of another orientation (in between:
// neither, such as the tilted normals estimated at the rim of a hole in a thin wall, whose
// neighbourhoods take in both sides).
constexpr double kFacingCos = 0.7;
constexpr double kWallCos = 0.3;

// Walls that face a fill candidate from all round, with no gap over 180 degrees between them, make
// an opening (a wall met at a concave edge faces it from one side only).
constexpr double kOpeningGap = M_PI;

// Projects guesses onto the local RMLS surface. One per thread (it keeps working memory).
class LocalSurface {
 public:
  LocalSurface(const Cloud& unit, const KnnIndex& index, const std::vector<float>& relative_density, const Settings& s)
      : unit_(unit), index_(index), relative_density_(relative_density), s_(s) {}

  // The WRANSAC band of the guess's neighbourhood (0 where it has no plane), for the cloud's
  // typical band.
  double bandAt(const Eigen::Vector3d& guess, const Eigen::Vector3d& side, double radius, Random& random) {
    const WeightedPlaneFit plane = localPlane(guess, side, radius, random);
    return plane.ok ? plane.band : 0.0;
  }

  Projection project(const Eigen::Vector3d& guess, const Eigen::Vector3d& side, double radius, Random& random) {
    Projection out;
    out.side = side;
    const WeightedPlaneFit plane = localPlane(guess, side, radius, random);
    if (!plane.ok || plane.inliers.size() < s_.min_support) return out;
    selectPlainNeighbours(plane, radius);
    // Plain MLS (the near neighbours, wide Gaussian weights, over their own PCA plane as standard
    // MLS takes it) is the most efficient fit on clean data. It is kept where nearly all weight lies
    // inside the noise band, as Gaussian noise alone leaves it, or where the robust fit (the
    // WRANSAC inliers over their plane, clumps weighed down, Tukey reweighting) agrees with it
    // within its noise: outliers that matter pull it farther.
    const bool clean_in_band = 1.0 - plane.inlier_weight_share < s_.clean_outside_share;
    const Frame wransac(plane.normal, plane.centroid);
    SurfaceFit fit = fitOver(pcaFrameOf(near_, wransac), near_, plain_weights_, 0, !clean_in_band, radius);
    // The band of a neighbourhood cut off on one side (at a border) can come out well below the
    // noise, leaving much weight outside: it is clean all the same where plain MLS leaves almost
    // none of it beyond the cloud's typical band.
    const bool clean = clean_in_band || fit.heights.share_beyond < s_.clean_residual_share;
    if (!clean) {
      SurfaceFit robust = fitOver(wransac, plane.inliers, weights_, s_.robust_iterations, false, radius);
      if (!(std::abs(plane.normal.dot(fit.point - robust.point)) <= s_.consistency * fit.heights.error)) fit = robust;
    }
    out.point = guess + fit.point;
    out.normal = fit.normal;
    const Eigen::Vector3d toward = s_.normals && fit.input_normal.norm() > 0 ? fit.input_normal : s_.viewpoint - out.point;
    if (out.normal.dot(toward) < 0) out.normal = -out.normal;
    out.curvature = plane.curvature;
    out.rgb = fit.rgb;
    // A guess that the surface is far from (an isolated outlier's cell) is not moved onto it but dropped.
    out.ok = fit.heights.ok && out.point.allFinite() && out.normal.allFinite() && (out.point - guess).norm() <= s_.max_move;
    return out;
  }

  // Offsets from a projected point to the input points within `radius` that lie on its tangent
  // plane (within twice the inlier band), for the hole test: outliers must not "surround" it, so
  // points isolated among the others here (sparse outliers near the plane) are left out too.
  // Where it was fitted to one side of the input's normals, only the points facing along it
  // count; those in the band that face it from another orientation go to wallsFacing().
  const std::vector<Eigen::Vector3d>& offsetsAlong(const Projection& pr, double radius) {
    index_.withinRadius(pr.point.cast<float>(), static_cast<float>(radius), idx_, sq_, false);
    keepSide(pr.side);
    offsets_.clear();
    walls_.clear();
    if (idx_.empty()) return offsets_;
    local_density_.clear();
    for (std::uint32_t j : idx_) local_density_.push_back(relative_density_[j]);
    const float isolated = kIsolatedDensity * quantile(local_density_, 0.75);
    for (std::uint32_t j : idx_) {
      if (relative_density_[j] < isolated) continue;
      const Eigen::Vector3d d = unit_[j].getVector3fMap().cast<double>() - pr.point;
      if (std::abs(d.dot(pr.normal)) > 2 * s_.inlier_distance) continue;
      const Eigen::Vector3d n = unit_[j].getNormalVector3fMap().cast<double>();
      if (pr.side.isZero() || !n.allFinite() || std::abs(n.dot(pr.normal)) >= kFacingCos)
        offsets_.push_back(d);
      else if (std::abs(n.dot(pr.normal)) < kWallCos && n.dot(d) < 0 && d.dot(pr.normal) < 0)
        walls_.push_back(d);
    }
    return offsets_;
  }

  // The last offsetsAlong()'s input points of another orientation that face the projection from
  // behind its surface (the side its normal turns away from): where they ring it, it lies in an
  // opening through the material that the sensors saw into (a mug's handle), whose walls they
  // are, not in a hole of the surface. (Walls in front of it ring the bottom of a cup.)
  const std::vector<Eigen::Vector3d>& wallsFacing() const { return walls_; }

 private:
  // The guess's neighbours (idx_, offsets_): first those within `radius` (inner_, with their
  // Gaussian and clump weights), whose WRANSAC plane it returns, then the others out to
  // hypot(radius, step), so that plain MLS finds the surface's points within `radius` of the
  // guess's foot on that plane when the guess lies up to a step off it; only those facing `side`
  // (keepSide). Not ok with too few.
  WeightedPlaneFit localPlane(const Eigen::Vector3d& guess, const Eigen::Vector3d& side, double radius, Random& random) {
    index_.withinRadius(guess.cast<float>(), static_cast<float>(std::hypot(radius, s_.step)), idx_, sq_, false);
    keepSide(side);
    inner_ = innerFirst(radius);
    // Fewer neighbours than a surface of min_density_share of the typical density would give: a
    // clump of sparse outliers, which the adaptive WRANSAC band would otherwise take for a surface
    // (and hole filling would grow on).
    if (inner_ < 3 || double(inner_) < s_.min_neighbours_per_area * radius * radius) return {};
    offsets_.resize(idx_.size());
    weights_.resize(inner_);
    for (std::size_t j = 0; j < idx_.size(); ++j) offsets_[j] = unit_[idx_[j]].getVector3fMap().cast<double>() - guess;
    // A guess far from the data (inside a hole) widens its bandwidth by its distance to the
    // nearest point, so that the rim all round weighs alike instead of the nearest point alone.
    nearest_sq_ = double(*std::min_element(sq_.begin(), sq_.begin() + inner_));
    const double bandwidth_sq = s_.bandwidth * s_.bandwidth + nearest_sq_;
    for (std::size_t j = 0; j < inner_; ++j) {
      // Points of clumps denser than the cloud usually is (small outlier clusters, overlapping
      // scans) weigh as the same area of surface would.
      weights_[j] = std::min(1.0f, 1.0f / relative_density_[idx_[j]]) * std::exp(-offsets_[j].squaredNorm() / bandwidth_sq);
    }
    return fitPlaneWeightedRansac(offsets_.data(), weights_.data(), inner_, s_.ransac, random);
  }

  // Drops from idx_ and sq_ the neighbours whose input normals face away from `side` (more than
  // 90 degrees off): the other side of a wall thinner than the neighbourhood. Points without a
  // normal stay.
  void keepSide(const Eigen::Vector3d& side) {
    if (side.isZero()) return;
    std::size_t kept = 0;
    for (std::size_t j = 0; j < idx_.size(); ++j) {
      const Eigen::Vector3d n = unit_[idx_[j]].getNormalVector3fMap().cast<double>();
      if (n.dot(side) < 0) continue;
      idx_[kept] = idx_[j];
      sq_[kept] = sq_[j];
      ++kept;
    }
    idx_.resize(kept);
    sq_.resize(kept);
  }

  // Reorders idx_ and sq_ so that the neighbours within `radius` come first; returns their count.
  std::size_t innerFirst(double radius) {
    const float limit = static_cast<float>(radius * radius);
    std::size_t inner = 0;
    for (std::size_t j = 0; j < idx_.size(); ++j)
      if (sq_[j] < limit) {
        std::swap(idx_[j], idx_[inner]);
        std::swap(sq_[j], sq_[inner]);
        ++inner;
      }
    return inner;
  }

  // Plain MLS's neighbours (near_) and their weights (plain_weights_): those within `radius` of
  // the guess's foot on `plane` and within kPlainBands bands of it, weighted by their distance
  // to the foot. Taken round the guess instead, which may lie a few noise sigmas off the surface
  // where the noise spreads it over two cells, the ball would keep the rim's points on the
  // guess's side and lose the others, and tilt the fit towards the guess.
  void selectPlainNeighbours(const WeightedPlaneFit& plane, double radius) {
    const Eigen::Vector3d foot = plane.normal * plane.normal.dot(plane.centroid);
    const double bandwidth_sq = s_.plain_bandwidth * s_.plain_bandwidth + nearest_sq_;
    near_.clear();
    plain_weights_.assign(idx_.size(), 0.0);
    for (std::size_t j = 0; j < idx_.size(); ++j) {
      const double from_foot_sq = (offsets_[j] - foot).squaredNorm();
      if (from_foot_sq >= radius * radius || std::abs(plane.normal.dot(offsets_[j] - plane.centroid)) >= kPlainBands * plane.band) continue;
      near_.push_back(static_cast<std::uint32_t>(j));
      plain_weights_[j] = std::exp(-from_foot_sq / bandwidth_sq);
    }
  }

  // The plane through the mean of the neighbours `members` along their least spread (PCA), its
  // normal on the side of `wransac`'s; `wransac` itself where they do not span a plane.
  Frame pcaFrameOf(const std::vector<std::uint32_t>& members, const Frame& wransac) const {
    const PcaPlane plane = planeByPca(offsets_.data(), nullptr, members);
    if (!plane.ok) return wransac;
    return Frame(plane.normal.dot(wransac.n) < 0 ? -plane.normal : plane.normal, plane.centroid);
  }

  // The height polynomial over the plane `frame` fitted to the neighbours `members` with
  // weights w (and its standard error `with_error`), the guess moved onto it, and the members'
  // weighted mean colour and input normal.
  SurfaceFit fitOver(const Frame& frame, const std::vector<std::uint32_t>& members, const std::vector<double>& w,
                     int robust_iterations, bool with_error, double radius) {
    uvw_.clear();
    member_weights_.clear();
    SurfaceFit fit;
    double weight_sum = 0;
    for (std::uint32_t j : members) {
      const Eigen::Vector3d d = offsets_[j] - frame.origin;
      uvw_.emplace_back(d.dot(frame.e1), d.dot(frame.e2), d.dot(frame.n));
      member_weights_.push_back(w[j]);
      const Point& p = unit_[idx_[j]];
      fit.rgb += w[j] * Eigen::Vector3d(p.r, p.g, p.b);
      if (s_.normals) fit.input_normal += w[j] * p.getNormalVector3fMap().cast<double>();
      weight_sum += w[j];
    }
    if (weight_sum > 0) fit.rgb /= weight_sum;
    const double u0 = frame.u0(), v0 = frame.v0();
    const HeightFit& f = fit.heights = HeightPolynomial(orderFor(members.size()), radius, s_.tukey_cutoff)
                                           .fit(uvw_, member_weights_, robust_iterations, u0, v0, with_error, s_.typical_band);
    fit.point = frame.origin + u0 * frame.e1 + v0 * frame.e2 + f.height * frame.n;
    fit.normal = (frame.n - f.du * frame.e1 - f.dv * frame.e2).normalized();
    return fit;
  }

  // The configured order, lowered until there are at least two inliers per coefficient.
  int orderFor(std::size_t inliers) const {
    int order = s_.order;
    while (order > 0 && inliers < std::size_t(order == 2 ? 12 : 6)) --order;
    return order;
  }

  const Cloud& unit_;
  const KnnIndex& index_;
  const std::vector<float>& relative_density_;
  const Settings& s_;
  std::vector<std::uint32_t> idx_;
  std::vector<float> sq_, local_density_;
  std::vector<Eigen::Vector3d> offsets_, uvw_;
  std::vector<double> weights_, plain_weights_, member_weights_;
  std::vector<std::uint32_t> near_;
  std::size_t inner_ = 0;    // idx_[0..inner_) lie within the radius of the guess
  double nearest_sq_ = 0;    // squared distance from the guess to its nearest neighbour
  std::vector<Eigen::Vector3d> walls_;
};

// h = mu + k * sigma of the points' mean distances to their k nearest neighbours, with mu and
// sigma estimated robustly (median, scaled median absolute deviation): sparse outliers have huge
// mean distances and would otherwise inflate h and with it every neighbourhood.
double weightFactor(const KnnIndex& index, const RmlsParams& p) {
  std::vector<float> mean = meanNeighbourDistances(index, static_cast<std::size_t>(p.weight_neighbours), p.threads, "RMLS weights");
  const double mu = median(mean);
  for (float& m : mean) m = static_cast<float>(std::abs(m - mu));
  const double sigma = robustSigma(mean);
  return std::max(mu + p.weight_stddev_multiplier * sigma, 1e-12);
}

Settings settingsFor(const RmlsParams& p, const Normalisation& norm, double h_unit, const CloudData& input) {
  Settings s;
  s.step = p.step / norm.scale;
  s.h = h_unit;
  s.radius = p.radius > 0            ? p.radius / norm.scale
             : p.radius_in_steps > 0 ? p.radius_in_steps * s.step
                                     : std::max(3 * s.h, 1.5 * s.step);
  s.bandwidth = p.bandwidth_in_radii * s.radius;
  s.plain_bandwidth = p.plain_bandwidth_in_radii * s.radius;
  s.hole_radius = s.radius + 0.5 * p.max_hole_steps * s.step;
  s.min_support = static_cast<std::size_t>(std::max(3, p.min_support));
  s.robust_iterations = std::max(0, p.robust_iterations);
  s.tukey_cutoff = p.tukey_cutoff_sigmas;
  s.clean_outside_share = p.clean_outside_share;
  s.clean_residual_share = p.clean_residual_share;
  s.consistency = p.consistency_in_errors;
  s.max_move = p.max_move_steps * s.step;
  s.inlier_distance = p.inlier_distance > 0 ? p.inlier_distance / norm.scale : 0.5 * s.h;
  s.order = std::clamp(p.polynomial_order, 0, 2);
  s.hole_angle_gap = p.hole_angle_gap;
  s.ransac.inlier_distance = s.inlier_distance;
  s.ransac.confidence = p.ransac_confidence;
  s.ransac.min_iterations = p.ransac_min_iterations;
  s.ransac.max_iterations = p.ransac_max_iterations;
  s.ransac.band_sigmas = p.band_sigmas;
  s.normals = input.fields.normals;
  s.viewpoint = norm.toUnit(Eigen::Vector3d::Zero());
  return s;
}

// The grid's initial guesses: a cell's points' centroid, one for each side of a thin wall where
// the input has normals.
struct Guesses {
  std::vector<CellKey> cells;            // sorted; a cell twice where both sides of a wall lie in it
  std::vector<Eigen::Vector3d> centroids;
  std::vector<Eigen::Vector3d> sides;    // the mean input normal of its points (zero without normals)
};

// The points `members` of one cell split by the orientation of their input normals along the
// cell's principal normal direction: those facing one way, and those facing the other.
void addCellGuesses(const Cloud& unit, CellKey key, const std::vector<std::uint32_t>& members, bool normals, Guesses& out) {
  auto add = [&](const std::vector<std::uint32_t>& group, const Eigen::Vector3d& side) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::uint32_t i : group) sum += unit[i].getVector3fMap().cast<double>();
    out.cells.push_back(key);
    out.centroids.push_back(sum / double(group.size()));
    out.sides.push_back(side);
  };
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  if (normals)
    for (std::uint32_t i : members) {
      const Eigen::Vector3d n = unit[i].getNormalVector3fMap().cast<double>();
      if (n.allFinite()) scatter += n * n.transpose();
    }
  if (scatter.isZero()) return add(members, Eigen::Vector3d::Zero());
  const Eigen::Vector3d axis = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors().col(2);
  std::vector<std::uint32_t> groups[2];
  Eigen::Vector3d sums[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  for (std::uint32_t i : members) {
    const Eigen::Vector3d n = unit[i].getNormalVector3fMap().cast<double>();
    const int g = n.dot(axis) < 0 ? 1 : 0;
    groups[g].push_back(i);
    if (n.allFinite()) sums[g] += n;
  }
  const auto sideOf = [&](int g) { return sums[g].isZero() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(sums[g].normalized()); };
  if (groups[0].size() >= 2 && groups[1].size() >= 2) {
    add(groups[0], sideOf(0));
    add(groups[1], sideOf(1));
  } else {
    const int larger = groups[0].size() >= groups[1].size() ? 0 : 1;
    add(groups[larger], sideOf(larger));
  }
}

Guesses initialGuesses(const Cloud& unit, double step, bool normals) {
  std::vector<std::pair<CellKey, std::uint32_t>> keyed(unit.size());
  for (std::size_t i = 0; i < unit.size(); ++i)
    keyed[i] = {keyOf(cellOf(unit[i].getVector3fMap().cast<double>(), step)), static_cast<std::uint32_t>(i)};
  std::sort(keyed.begin(), keyed.end());
  Guesses out;
  std::vector<std::uint32_t> members;
  for (std::size_t b = 0, e = 0; b < keyed.size(); b = e) {
    members.clear();
    for (e = b; e < keyed.size() && keyed[e].first == keyed[b].first; ++e) members.push_back(keyed[e].second);
    addCellGuesses(unit, keyed[b].first, members, normals, out);
  }
  return out;
}

Eigen::Vector3d cornerOf(CellKey k, double step) { return cellOfKey(k).cast<double>().matrix() * step; }

// An empty cell that hole filling tries, its first guess, and the surface next to it.
struct Candidate {
  CellKey cell;
  Eigen::Vector3d guess;
  const Projection* parent;
};

class Resampler {
  static constexpr std::size_t kMaxBandSamples = 1000;
  static constexpr std::uint64_t kBandStream = std::uint64_t(1) << 50;  // random streams apart from the projections'

 public:
  Resampler(const Cloud& unit, const KnnIndex& index, const std::vector<float>& relative_density, const Settings& s,
            const RmlsParams& p)
      : unit_(unit), index_(index), relative_density_(relative_density), s_(s), p_(p) {}

  // Projects the grid guesses of the occupied cells.
  std::vector<Projection> projectGrid(const Guesses& guesses) {
    std::vector<Projection> out(guesses.cells.size());
    Progress progress("RMLS projection", guesses.cells.size());
    const std::int64_t n = static_cast<std::int64_t>(guesses.cells.size());
#pragma omp parallel num_threads(threadCount(p_.threads))
    {
      LocalSurface surface(unit_, index_, relative_density_, s_);
#pragma omp for schedule(dynamic, 256)
      for (std::int64_t i = 0; i < n; ++i) {
        Random random(p_.seed, static_cast<std::uint64_t>(i));
        out[i] = surface.project(guesses.centroids[i], guesses.sides[i], s_.radius, random);
        progress.advance();
      }
    }
    return out;
  }

  // The median WRANSAC band over an even sample of the grid guesses: a sixteenth of them, at
  // least 64 and at most kMaxBandSamples (a median that close needs no more, and on a small
  // cloud a full pass would cost as much as the projection).
  double typicalBand(const Guesses& guesses) {
    const std::vector<Eigen::Vector3d>& centroids = guesses.centroids;
    const std::size_t samples = std::clamp(centroids.size() / 16, std::min<std::size_t>(centroids.size(), 64), kMaxBandSamples);
    const std::size_t stride = std::max<std::size_t>(1, centroids.size() / std::max<std::size_t>(1, samples));
    const std::int64_t n = static_cast<std::int64_t>((centroids.size() + stride - 1) / stride);
    std::vector<double> bands(static_cast<std::size_t>(n), 0.0);
#pragma omp parallel num_threads(threadCount(p_.threads))
    {
      LocalSurface surface(unit_, index_, relative_density_, s_);
#pragma omp for schedule(dynamic, 16)
      for (std::int64_t i = 0; i < n; ++i) {
        Random random(p_.seed, kBandStream + static_cast<std::uint64_t>(i));
        bands[i] = surface.bandAt(centroids[i * stride], guesses.sides[i * stride], s_.radius, random);
      }
    }
    bands.erase(std::remove(bands.begin(), bands.end(), 0.0), bands.end());
    return bands.empty() ? 0.0 : median(std::move(bands));
  }

  // Rounds of hole filling from the occupied cells inwards; returns the accepted projections.
  std::vector<Projection> fillHoles(const std::vector<CellKey>& occupied, const std::vector<Projection>& grid) {
    std::unordered_set<CellKey> taken(occupied.begin(), occupied.end());
    std::vector<std::pair<CellKey, Projection>> frontier;
    for (std::size_t i = 0; i < occupied.size(); ++i)
      if (grid[i].ok) frontier.emplace_back(occupied[i], grid[i]);
    std::vector<Projection> filled;
    const int rounds = p_.max_hole_steps / 2 + 1;
    Progress progress("RMLS hole filling", static_cast<std::size_t>(rounds));
    for (int round = 0; round < rounds && !frontier.empty(); ++round) {
      const std::vector<Candidate> candidates = candidatesNextTo(frontier, taken);
      const std::vector<Projection> tried = tryCandidates(candidates, round);
      frontier.clear();
      // Each accepted point takes the empty cell it landed in; the first in cell order wins.
      for (const Projection& pr : tried) {
        if (!pr.ok) continue;
        const CellKey landed = keyOf(cellOf(pr.point, s_.step));
        if (!taken.insert(landed).second) continue;
        frontier.emplace_back(landed, pr);
        filled.push_back(pr);
      }
      progress.advance();
    }
    return filled;
  }

 private:
  // The empty cells next to the frontier (26-neighbourhood) that the frontier's local surface
  // passes through: a cell's centre, moved onto the tangent plane of its frontier neighbour,
  // must stay in the cell. This cheap test drops the cells above and below the surface before
  // the full tests. Each comes with that moved centre as its guess; sorted by cell.
  std::vector<Candidate> candidatesNextTo(const std::vector<std::pair<CellKey, Projection>>& frontier,
                                          const std::unordered_set<CellKey>& taken) const {
    std::vector<Candidate> out;
    for (const auto& [key, surface] : frontier) {
      const Eigen::Array3i c = cellOfKey(key);
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            const Eigen::Array3i n = c + Eigen::Array3i(dx, dy, dz);
            if ((n < 0).any() || (n > kCellLimit).any()) continue;
            const CellKey nk = keyOf(n);
            if (taken.count(nk)) continue;
            const Eigen::Vector3d centre = cornerOf(nk, s_.step) + Eigen::Vector3d::Constant(0.5 * s_.step);
            const Eigen::Vector3d on_plane = centre - surface.normal * surface.normal.dot(centre - surface.point);
            if (keyOf(cellOf(on_plane, s_.step)) == nk) out.push_back({nk, on_plane, &surface});
          }
    }
    std::stable_sort(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) { return a.cell < b.cell; });
    out.erase(std::unique(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) { return a.cell == b.cell; }), out.end());
    return out;
  }

  // A candidate is accepted when input points surround its projection (no angle gap above the
  // limit): inside a hole, not beyond a border.
  std::vector<Projection> tryCandidates(const std::vector<Candidate>& candidates, int round) {
    std::vector<Projection> out(candidates.size());
    const std::int64_t n = static_cast<std::int64_t>(candidates.size());
#pragma omp parallel num_threads(threadCount(p_.threads))
    {
      LocalSurface surface(unit_, index_, relative_density_, s_);
#pragma omp for schedule(dynamic, 64)
      for (std::int64_t i = 0; i < n; ++i) {
        Random random(p_.seed, (std::uint64_t(round + 1) << 40) + static_cast<std::uint64_t>(i));
        const Candidate& c = candidates[i];
        Projection pr = surface.project(c.guess, c.parent->side, s_.hole_radius, random);
        // It must continue its neighbour's surface, be surrounded by it, and not lie in an opening.
        pr.ok = pr.ok && std::abs(c.parent->normal.dot(pr.point - c.parent->point)) <= 2 * s_.inlier_distance &&
                largestAngleGap(pr.normal, surface.offsetsAlong(pr, s_.hole_radius)) <= s_.hole_angle_gap &&
                largestAngleGap(pr.normal, surface.wallsFacing()) > kOpeningGap;
        out[i] = pr;
      }
    }
    return out;
  }

  const Cloud& unit_;
  const KnnIndex& index_;
  const std::vector<float>& relative_density_;
  const Settings& s_;
  const RmlsParams& p_;
};

// Every point's count of neighbours within `radius` relative to the typical (median) count; all
// 1 when `radius` is 0.
// `typical` receives that median count (0 when `radius` is 0).
std::vector<float> relativeDensities(const KnnIndex& index, double radius, int threads, float& typical) {
  std::vector<float> count(index.size(), 1.0f);
  typical = 0;
  if (!(radius > 0)) return count;
  forEachNeighbourhood(index, 0, static_cast<float>(radius), threads, "RMLS density",
                       [&count](std::size_t i, const std::uint32_t*, const float*, std::size_t n) { count[i] = float(std::max<std::size_t>(1, n)); });
  typical = median(count);
  for (float& c : count) c /= typical;
  return count;
}

// Caps the WRANSAC band at `cap` times the cloud's typical band: a cluster of outliers a few
// noise sigmas off the surface widens its neighbourhood's band until it holds the cluster, which
// then passes for noise, while the cloud's noise widens the band everywhere.
void capBand(double cap, Settings& s) {
  if (!(s.typical_band > 0)) return;
  s.ransac.band_max = std::min(s.ransac.band_max, cap * s.typical_band / s.inlier_distance);
  s.ransac.band_min = std::min(s.ransac.band_min, s.ransac.band_max);
}

// The cosine between two projections' normals: signed where both were fitted to one side of the
// input's oriented normals (the two sides of a thin wall face away from each other), else of
// the unoriented normals.
double orientationCos(const Projection& a, const Projection& b) {
  const double cos = a.normal.dot(b.normal);
  return a.side.isZero() || b.side.isZero() ? std::abs(cos) : cos;
}

// Projections with normals this close (25 degrees) share an orientation: one may back the other.
constexpr double kBackingCos = 0.9;
// Projections at more than this angle (45 degrees) to another lie on another surface.
constexpr double kSeparatingCos = 0.7;

// The projections' typical spacing, at least `step`: the median distance to the fourth nearest
// other one. On the grid a cell's four edge neighbours lie a step away; in a random sampling
// the fourth nearest point lies about the mean spacing away (when upsampling, occupied cells lie
// as far apart as the input's points), where the nearest lies only half as far.
double typicalSpacing(const KnnIndex& index, double step, int threads) {
  std::vector<double> fourth(index.size(), 0.0);
  forEachNeighbourhood(index, 5, 0, threads, "RMLS backing spacing",
                       [&fourth](std::size_t i, const std::uint32_t*, const float* sq, std::size_t n) {
                         if (n > 1) fourth[i] = std::sqrt(double(*std::max_element(sq, sq + n)));
                       });
  return std::max(step, median(std::move(fourth)));
}

// How well the projections round a projection back it (see the header, step 6).
struct Backing {
  double offset = -1;      // median distance to the tangent planes of the backers; -1: too few backers
  double separation = 0;   // how far beyond another surface's tangent plane it lies from its backers
};

// How far `p` lies beyond the tangent plane of one of `walls` (projections of other orientations
// round it) that has at least three quarters of `backers` on its other side: a projection that
// continues a surface past the edge where another surface meets it (a cluster off the side of a
// can near its rim lies in the band of the lid's plane, which its projection then extends).
double separationFrom(const Projection& p, const std::vector<const Projection*>& backers, const std::vector<const Projection*>& walls) {
  double separation = 0;
  for (const Projection* wall : walls) {
    const double side = wall->normal.dot(p.point - wall->point);
    std::size_t opposite = 0;
    for (const Projection* b : backers)
      if (wall->normal.dot(b->point - wall->point) * side < 0) ++opposite;
    if (4 * opposite >= 3 * backers.size()) separation = std::max(separation, std::abs(side));
  }
  return separation;
}

// The backing of each ok projection by the projections within `backing_spacings` typical
// spacings: those that share its orientation back it, those at more than 45 degrees to it may
// separate it from them.
std::vector<Backing> backingOf(const std::vector<Projection>& projections, double step, const RmlsParams& p) {
  Cloud points;
  std::vector<std::uint32_t> which;
  for (std::size_t i = 0; i < projections.size(); ++i)
    if (projections[i].ok) {
      Point q;
      q.getVector3fMap() = projections[i].point.cast<float>();
      points.push_back(q);
      which.push_back(static_cast<std::uint32_t>(i));
    }
  std::vector<Backing> backing(projections.size());
  if (points.size() < 2) return backing;
  const KnnIndex index(points, p.threads);
  const float reach = static_cast<float>(p.backing_spacings * typicalSpacing(index, step, p.threads));
  forEachNeighbourhood(index, 0, reach, p.threads, "RMLS backing",
                       [&](std::size_t a, const std::uint32_t* idx, const float*, std::size_t n) {
                         const Projection& pa = projections[which[a]];
                         std::vector<double> off_plane;
                         std::vector<const Projection*> backers, walls;
                         for (std::size_t k = 0; k < n; ++k) {
                           if (idx[k] == a) continue;
                           const Projection& pb = projections[which[idx[k]]];
                           if (orientationCos(pa, pb) >= kBackingCos) {
                             off_plane.push_back(std::abs(pb.normal.dot(pa.point - pb.point)));
                             backers.push_back(&pb);
                           } else if (std::abs(pb.normal.dot(pa.normal)) < kSeparatingCos) {
                             walls.push_back(&pb);
                           }
                         }
                         if (backers.size() < std::size_t(p.min_backing)) return;
                         backing[which[a]] = {median(std::move(off_plane)), separationFrom(pa, backers, walls)};
                       });
  return backing;
}

// Drops the projections that the projections around them do not back (see the header, step 6):
// too few backers, off their tangent planes, or beyond another surface's from them; returns how many.
std::size_t dropUnbacked(std::vector<Projection>& projections, double step, const RmlsParams& p) {
  const std::vector<Backing> backing = backingOf(projections, step, p);
  std::vector<double> offsets;
  for (const Backing& b : backing)
    if (b.offset >= 0) offsets.push_back(b.offset);
  const double limit = p.max_backing_offset > 0 && !offsets.empty() ? p.max_backing_offset * median(std::move(offsets))
                                                                    : std::numeric_limits<double>::infinity();
  std::size_t dropped = 0;
  for (std::size_t i = 0; i < projections.size(); ++i) {
    const Backing& b = backing[i];
    if (projections[i].ok && !(b.offset >= 0 && b.offset <= limit && b.separation <= limit)) projections[i].ok = false, ++dropped;
  }
  return dropped;
}

// Projections this close along their normal (in steps), with normals this close, are on the same surface.
constexpr double kSameSurfaceSteps = 0.5;
constexpr double kSameSurfaceCos = 0.7;

bool onSameSurface(const Projection& a, const Projection& b, double step) {
  return std::abs(a.normal.dot(b.point - a.point)) <= kSameSurfaceSteps * step && orientationCos(a, b) >= kSameSurfaceCos;
}

// Projections that landed in the same cell on the same surface become one, their mean (the
// others are no longer ok); returns how many were merged away. A noisy surface spreads over two
// cells across it, and the guess of each lies on its own side: each fit leans a little towards
// the points of its own cell, the one up, the other down, and their mean evens that out.
std::size_t mergeSameSurface(std::vector<Projection>& projections, double step) {
  std::vector<std::pair<CellKey, std::uint32_t>> landed;
  for (std::size_t i = 0; i < projections.size(); ++i)
    if (projections[i].ok) landed.emplace_back(keyOf(cellOf(projections[i].point, step)), static_cast<std::uint32_t>(i));
  std::sort(landed.begin(), landed.end());
  std::size_t merged = 0;
  for (std::size_t b = 0, e = 0; b < landed.size(); b = e) {
    while (e < landed.size() && landed[e].first == landed[b].first) ++e;
    Projection& first = projections[landed[b].second];
    Projection sum = first;
    int count = 1;
    for (std::size_t k = b + 1; k < e; ++k) {
      Projection& other = projections[landed[k].second];
      if (!onSameSurface(first, other, step)) continue;
      sum.point += other.point;
      sum.normal += other.normal.dot(first.normal) < 0 ? -other.normal : other.normal;
      sum.curvature += other.curvature;
      sum.rgb += other.rgb;
      other.ok = false;
      ++count;
    }
    merged += std::size_t(count - 1);
    first.point = sum.point / count;
    first.normal = sum.normal.normalized();
    first.curvature = sum.curvature / count;
    first.rgb = sum.rgb / count;
  }
  return merged;
}

void appendPoint(const Projection& pr, const Normalisation& norm, bool color, CloudData& out) {
  Point p;
  p.getVector3fMap() = norm.toWorld(pr.point).cast<float>();
  p.getNormalVector3fMap() = pr.normal.cast<float>();
  p.curvature = static_cast<float>(pr.curvature);
  if (color) {
    p.r = static_cast<std::uint8_t>(std::lround(std::clamp(pr.rgb.x(), 0.0, 255.0)));
    p.g = static_cast<std::uint8_t>(std::lround(std::clamp(pr.rgb.y(), 0.0, 255.0)));
    p.b = static_cast<std::uint8_t>(std::lround(std::clamp(pr.rgb.z(), 0.0, 255.0)));
  }
  out.file_index.push_back(static_cast<std::uint32_t>(out.cloud.size()));
  out.cloud.push_back(p);
}

void checkParams(const RmlsParams& p, double scale) {
  if (!(p.step > 0)) throw InputError("step", "must be positive");
  if (p.radius < 0) throw InputError("radius", "must not be negative");
  if (p.polynomial_order < 0 || p.polynomial_order > 2) throw InputError("order", "must be 0, 1 or 2");
  if (p.max_hole_steps < 0) throw InputError("max_hole_steps", "must not be negative");
  if (scale / p.step > double(kCellLimit))
    throw InputError("step", "too small for the cloud's extent (" + std::to_string(scale) + " m): over 2 million cells an axis");
}

}  // namespace

RmlsResult resampleRmls(const CloudData& input, const RmlsParams& params) {
  RmlsResult result;
  if (input.cloud.empty()) return result;
  const Normalisation norm = normalisationOf(input.cloud);
  checkParams(params, norm.scale);
  Cloud unit = input.cloud;
  for (Point& p : unit) p.getVector3fMap() = norm.toUnit(p.getVector3fMap().cast<double>()).cast<float>();
  const KnnIndex index(unit, params.threads);
  Settings s = settingsFor(params, norm, weightFactor(index, params), input);
  result.h = s.h * norm.scale;
  result.radius = s.radius * norm.scale;
  result.inlier_distance = s.inlier_distance * norm.scale;

  float typical_count = 0;
  const double density_radius = params.density_radius_in_h * s.h;
  const std::vector<float> relative_density = relativeDensities(index, density_radius, params.threads, typical_count);
  // A surface of typical density puts about typical_count (r / density_radius)^2 points within r.
  if (typical_count > 0) s.min_neighbours_per_area = params.min_density_share * typical_count / (density_radius * density_radius);
  const Guesses guesses = initialGuesses(unit, s.step, input.fields.normals && params.normal_sides);
  if (params.band_cap_in_typical > 0 || params.clean_residual_share > 0)
    s.typical_band = Resampler(unit, index, relative_density, s, params).typicalBand(guesses);
  if (params.band_cap_in_typical > 0) capBand(params.band_cap_in_typical, s);
  Resampler resampler(unit, index, relative_density, s, params);
  std::vector<Projection> grid = resampler.projectGrid(guesses);
  if (params.min_backing > 0) result.unbacked = dropUnbacked(grid, s.step, params);
  result.merged = mergeSameSurface(grid, s.step);
  const std::vector<Projection> holes = params.fill_holes ? resampler.fillHoles(guesses.cells, grid) : std::vector<Projection>{};

  result.cloud.fields.normals = result.cloud.fields.curvature = true;
  result.cloud.fields.color = input.fields.color;
  result.grid_points = grid.size();
  result.hole_points = holes.size();
  for (const std::vector<Projection>* set : {&std::as_const(grid), &holes})
    for (const Projection& pr : *set)
      if (pr.ok) appendPoint(pr, norm, input.fields.color, result.cloud);
  result.dropped = grid.size() + holes.size() - result.cloud.size() - result.merged;
  result.cloud.cloud.width = static_cast<std::uint32_t>(result.cloud.cloud.size());
  result.cloud.cloud.height = 1;
  result.cloud.width = result.cloud.cloud.width;
  result.cloud.height = 1;
  return result;
}

}  // namespace kitchenmap
