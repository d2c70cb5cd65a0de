// RMLS on surfaces of known geometry: error bounds, outlier robustness, hole filling,
// determinism.
#include <cmath>

#include <gtest/gtest.h>

#include <pcl/search/kdtree.h>
#include <pcl/surface/mls.h>

#include "core/errors.h"
#include "core/random.h"
#include "resampling/rmls.h"
#include "simulation/mesh_io.h"
#include "simulation/mesh_surface.h"
#include "simulation/surfaces.h"
#include "tests/support/test_support.h"

namespace kitchenmap {
namespace {

struct Case {
  const char* name;
  double noise, sparse, clustered;
  double max_rms;  // metres
  double max_p95;  // metres
};

class RmlsOnAPlane : public ::testing::TestWithParam<Case> {};

TEST_P(RmlsOnAPlane, StaysOnTheSurfaceAndCoversIt) {
  const Case c = GetParam();
  const auto plane = makePlanePatch(0.15);
  SurfaceSampling s;
  s.noise_stddev = c.noise;
  s.sparse_outliers = c.sparse;
  s.clustered_outliers = c.clustered;
  const SampledSurface input = sampleSurface(*plane, s);
  RmlsParams p;
  p.step = 0.005;
  p.threads = 2;
  const RmlsResult r = resampleRmls(fromCloud(input.cloud), p);
  const SurfaceError e = measureAgainst(*plane, r.cloud.cloud, referencePoints(*plane, 0.003, 2), 2 * p.step);
  EXPECT_LT(e.rms, c.max_rms) << c.name;
  EXPECT_LT(e.p95, c.max_p95) << c.name;
  EXPECT_GT(e.coverage, 0.97) << c.name;
  // The input itself is much worse: resampling really removed the noise.
  const SurfaceError before = measureAgainst(*plane, input.cloud, {}, 0);
  EXPECT_LT(e.rms, 0.5 * before.rms) << c.name;
}

INSTANTIATE_TEST_SUITE_P(Noise, RmlsOnAPlane,
                         ::testing::Values(Case{"clean_2mm", 0.002, 0, 0, 0.0006, 0.0012},
                                           // Isolated outlier groups find planes of their own, which no surface
                                           // round them backs: with those kept the RMS was theirs (1.4 mm).
                                           Case{"sparse10", 0.001, 0.10, 0, 0.0006, 0.0006},
                                           Case{"clustered30", 0.001, 0, 0.30, 0.0010, 0.0020}),
                         [](const auto& info) { return std::string(info.param.name); });

// `surface` sampled at 2 mm with Gaussian noise `noise` and a share `clustered` of clustered outliers.
SampledSurface sampled(const AnalyticSurface& surface, double noise, double clustered = 0) {
  SurfaceSampling s;
  s.noise_stddev = noise;
  s.clustered_outliers = clustered;
  return sampleSurface(surface, s);
}

// The RMS distance to `surface` of what RMLS makes of `input` with `p`.
double rmsAfterRmls(const AnalyticSurface& surface, const SampledSurface& input, const RmlsParams& p) {
  return measureAgainst(surface, resampleRmls(fromCloud(input.cloud), p).cloud.cloud, {}, 0).rms;
}

RmlsParams atStep5mm() {
  RmlsParams p;
  p.step = 0.005;
  return p;
}

// Robustness must not cost accuracy on clean data: against plain MLS (every neighbourhood taken
// as clean) on a closed surface with Gaussian noise only, the RMS may rise by at most 1%.
TEST(Rmls, IsAsAccurateAsPlainMlsOnCleanData) {
  const auto sphere = makeSphere(0.08);
  const SampledSurface input = sampled(*sphere, 0.002);
  RmlsParams p = atStep5mm();
  const double robust = rmsAfterRmls(*sphere, input, p);
  p.clean_outside_share = 1.0;
  EXPECT_LT(robust, 1.01 * rmsAfterRmls(*sphere, input, p));
}

// Where a few outlier clusters 4 mm off the surface fall into one neighbourhood on the same side
// (30% of the points are in clusters, so some do), the band adapted to their spread until it held
// them, they passed for noise, and the plain fit was pulled 2-3 mm towards them. The band is
// capped at the cloud's typical band, which the clusters elsewhere leave at the noise's: 0.39 mm
// against 0.45 without the cap (0.52 before a cell's points on one surface were merged, which
// averages some of the pulled points with good ones).
TEST(Rmls, OutlierClustersPilingUpDoNotWidenTheBand) {
  const auto plane = makePlanePatch(0.15);
  const SampledSurface input = sampled(*plane, 0.001, 0.30);
  RmlsParams p = atStep5mm();
  const double capped = rmsAfterRmls(*plane, input, p);
  p.band_cap_in_typical = 0;
  EXPECT_LT(capped, 0.9 * rmsAfterRmls(*plane, input, p));
  EXPECT_LT(capped, 0.00045);
}

// PCL's MLS (order 2, the same radius, every input point projected) on the same input.
double rmsAfterPclMls(const AnalyticSurface& surface, const SampledSurface& input, double radius) {
  pcl::MovingLeastSquares<Point, Point> mls;
  mls.setInputCloud(input.cloud.makeShared());
  mls.setSearchMethod(pcl::search::KdTree<Point>::Ptr(new pcl::search::KdTree<Point>));
  mls.setSearchRadius(radius);
  mls.setPolynomialOrder(2);
  Cloud out;
  mls.process(out);
  return measureAgainst(surface, out, {}, 0).rms;
}

// Plain MLS takes its neighbours round the guess's foot on the surface, with weights twice as
// wide as PCL's, and the two points of a column that noise spreads over two cells are merged:
// on clean noisy surfaces RMLS is more accurate than PCL's MLS at the same radius (bench_rmls:
// 0.96-0.97 of its RMS; before, 1.007 on the plane). A ball round a guess that lies off the
// surface kept the rim's points on its side, and each of the two points leaned towards its own cell.
TEST(Rmls, IsMoreAccurateThanPclMlsOnCleanNoisySurfaces) {
  for (const auto& surface : {makePlanePatch(0.3), makeSphere(0.08)}) {
    const SampledSurface input = sampled(*surface, 0.002);
    const RmlsResult ours = resampleRmls(fromCloud(input.cloud), atStep5mm());
    EXPECT_LT(measureAgainst(*surface, ours.cloud.cloud, {}, 0).rms, 0.99 * rmsAfterPclMls(*surface, input, ours.radius))
        << surface->name();
  }
}

// A surface with noise of 2 mm spreads over two cells across at a step of 5 mm. Their guesses
// land on the same surface, in the same cell: one point is kept per cell, not two.
TEST(Rmls, KeepsOnePointPerCellOfANoisySurface) {
  const auto plane = makePlanePatch(0.15);
  const RmlsResult r = resampleRmls(fromCloud(sampled(*plane, 0.002).cloud), atStep5mm());
  const double cells = (0.15 / 0.005) * (0.15 / 0.005);
  EXPECT_LT(double(r.cloud.size()), 1.1 * cells);
  EXPECT_GT(double(r.cloud.size()), 0.9 * cells);
  EXPECT_GT(r.merged, std::size_t(0.2 * cells));
}

// At a patch's border the WRANSAC band of the half-disc of neighbours can come out well below the
// noise, and such a neighbourhood was handed to the robust fit, which is no good there. It stays
// plain MLS where plain MLS leaves almost no weight beyond the cloud's typical band.
TEST(Rmls, KeepsPlainMlsAtTheBorderOfACleanPatch) {
  const auto plane = makePlanePatch(0.15);
  const SampledSurface input = sampled(*plane, 0.002);
  RmlsParams p = atStep5mm();
  const double ours = rmsAfterRmls(*plane, input, p);
  p.clean_outside_share = 1.0;
  // With the band's test alone: 1.3% above plain MLS.
  EXPECT_LT(ours, 1.005 * rmsAfterRmls(*plane, input, p));
}

// Every point that hole filling added (the output's last ones) lies on the surface, within
// `tolerance` metres: nothing was grown off it.
void expectFilledPointsOn(const AnalyticSurface& surface, const RmlsResult& r, double tolerance = 0.003) {
  ASSERT_LE(r.hole_points, r.cloud.size());
  for (std::size_t i = r.cloud.size() - r.hole_points; i < r.cloud.size(); ++i)
    EXPECT_LT(surface.distance(r.cloud.cloud[i].getVector3fMap().cast<double>()), tolerance) << "filled point " << i;
}

// Sparse outliers beyond a patch's border must not "surround" a fill candidate there.
TEST(Rmls, SparseOutliersDoNotLetHoleFillingPastTheBorder) {
  const auto plane = makePlanePatch(0.15);
  SurfaceSampling s;
  s.sparse_outliers = 0.10;
  const SampledSurface input = sampleSurface(*plane, s);
  RmlsParams p;
  p.step = 0.005;
  expectFilledPointsOn(*plane, resampleRmls(fromCloud(input.cloud), p));
}

// Around a small object the sparse outliers (uniform in its bounding box + 5 cm) are dense enough
// that a dozen of them can fall within one neighbourhood: the adaptive WRANSAC band took them for
// a surface, and hole filling grew sheets on them 2-4 cm off the box (RMS 29 mm of 117 filled
// points). Such neighbourhoods hold a few percent of the points a surface of the cloud's density gives.
TEST(Rmls, ClumpsOfSparseOutliersAroundASmallObjectAreNotTakenForSurface) {
  const auto box = sim::makeMeshSurface(sim::readMeshStanding(test::sharedData("meshes/box/003_cracker_box.obj")), "box");
  SurfaceSampling s;
  s.sparse_outliers = 0.10;
  const SampledSurface input = sampleSurface(*box, s);
  RmlsParams p;
  p.step = 0.005;
  const RmlsResult r = resampleRmls(fromCloud(input.cloud), p);
  expectFilledPointsOn(*box, r, p.step);  // at the box's edges a filled point may round the corner a little
  EXPECT_LT(measureAgainst(*box, r.cloud.cloud, {}, 0).rms, 0.0006);
  // The surface is still covered.
  EXPECT_GT(measureAgainst(*box, r.cloud.cloud, referencePoints(*box, 0.003, 2), 2 * p.step).coverage, 0.99);
  // The density check alone (the backing check drops most clumps' projections too).
  p.min_backing = 0;
  const double density_checked = measureAgainst(*box, resampleRmls(fromCloud(input.cloud), p).cloud.cloud, {}, 0).rms;
  p.min_density_share = 0;
  const double unchecked = measureAgainst(*box, resampleRmls(fromCloud(input.cloud), p).cloud.cloud, {}, 0).rms;
  EXPECT_LT(density_checked, 0.5 * unchecked);
  EXPECT_LT(density_checked, 0.0015);
}

// Cells that only a cluster of outliers occupies, off an edge of the box, give guesses whose
// WRANSAC plane is the cluster's or a chamfer across the edge: no projection of the faces round
// them continues it. Measured on this input: RMS 0.58 mm with them, 0.41 mm without.
TEST(Rmls, DropsProjectionsThatNoSurfaceRoundThemBacks) {
  const auto box = sim::makeMeshSurface(sim::readMeshStanding(test::sharedData("meshes/box/003_cracker_box.obj")), "box");
  const SampledSurface input = sampled(*box, 0.001, 0.30);
  RmlsParams p = atStep5mm();
  const RmlsResult backed = resampleRmls(fromCloud(input.cloud), p);
  p.min_backing = 0;
  const RmlsResult unchecked = resampleRmls(fromCloud(input.cloud), p);
  EXPECT_GT(backed.unbacked, 0u);
  EXPECT_EQ(unchecked.unbacked, 0u);
  const std::vector<Eigen::Vector3d> reference = referencePoints(*box, 0.003, 2);
  const SurfaceError e = measureAgainst(*box, backed.cloud.cloud, reference, 2 * p.step);
  EXPECT_LT(e.rms, 0.8 * measureAgainst(*box, unchecked.cloud.cloud, {}, 0).rms);
  EXPECT_GT(e.coverage, 0.99);
}

// Clusters off a can's side wall next to its rims lie in the band of the lid's and the bottom's
// planes, and their projections extend those planes past the wall; the lid's projections back
// them, but the wall's tangent planes separate them from those backers. RMS 0.575 mm when only
// the backers' tangent planes were checked, 0.642 with the offsets not checked at all.
TEST(Rmls, DoesNotExtendALidPastTheWallItMeets) {
  const auto can = sim::makeMeshSurface(sim::readMeshStanding(test::sharedData("meshes/can/005_tomato_soup_can.obj")), "can");
  const SampledSurface input = sampled(*can, 0.001, 0.30);
  const RmlsResult r = resampleRmls(fromCloud(input.cloud), atStep5mm());
  EXPECT_LT(measureAgainst(*can, r.cloud.cloud, {}, 0).rms, 0.00056);
  EXPECT_GT(measureAgainst(*can, r.cloud.cloud, referencePoints(*can, 0.003, 2), 0.01).coverage, 0.99);
}

// Upsampling (a step finer than the spacing) leaves occupied cells steps apart: the backing is
// sought within two of the projections' typical spacings (the fourth nearest's distance), not
// two steps, so the surface keeps its points. Taken as the nearest projection's distance, about
// half as far in a random sampling, the spacing let 1,441 of the 5,521 here go.
TEST(Rmls, BackingKeepsTheSurfaceWhenUpsampling) {
  const auto plane = makePlanePatch(0.15);
  const SampledSurface input = sampled(*plane, 0.002);
  RmlsParams p;
  p.step = 0.001;  // half the 2 mm spacing
  const RmlsResult r = resampleRmls(fromCloud(input.cloud), p);
  EXPECT_LT(double(r.unbacked), 0.01 * double(r.grid_points));
  EXPECT_GT(measureAgainst(*plane, r.cloud.cloud, referencePoints(*plane, 0.003, 2), 2 * p.step).coverage, 0.98);
}

TEST(Rmls, FillsHolesButNotBeyondTheBorder) {
  const auto sphere = makeSphere(0.08);
  SurfaceSampling s;
  s.noise_stddev = 0.0005;
  s.holes = 4;
  s.hole_diameter = 0.025;  // five steps of 5 mm
  const SampledSurface input = sampleSurface(*sphere, s);
  RmlsParams p;
  p.step = 0.005;
  // Reference points inside the holes, and coverage there within one step.
  std::vector<Eigen::Vector3d> in_holes;
  for (const Eigen::Vector3d& r : referencePoints(*sphere, 0.002, 3))
    for (const Eigen::Vector3d& c : input.hole_centres)
      if ((r - c).norm() < s.hole_diameter / 2) in_holes.push_back(r);
  ASSERT_GT(in_holes.size(), 100u);
  RmlsParams no_filling = p;
  no_filling.fill_holes = false;
  const RmlsResult without = resampleRmls(fromCloud(input.cloud), no_filling);
  const RmlsResult with = resampleRmls(fromCloud(input.cloud), p);
  const SurfaceError e_without = measureAgainst(*sphere, without.cloud.cloud, in_holes, p.step);
  const SurfaceError e_with = measureAgainst(*sphere, with.cloud.cloud, in_holes, p.step);
  EXPECT_GT(with.hole_points, 0u);
  EXPECT_LT(e_without.coverage, 0.75);
  EXPECT_GT(e_with.coverage, 0.95);
  EXPECT_LT(e_with.rms, 0.001);
  expectFilledPointsOn(*sphere, with);
}

// A 15 cm board seen from above (normals up) with a hole 5 steps across at its centre; with
// `lined`, the hole goes through the board, and the sensors saw its wall: a tube 1 cm deep below
// the top, its normals facing the axis.
CloudData boardWithAHole(bool lined) {
  constexpr double kHoleRadius = 0.0125;
  const auto plane = makePlanePatch(0.15);
  SurfaceSampling s;
  s.noise_stddev = 0.0005;
  Cloud points;
  for (const Point& p : sampleSurface(*plane, s).cloud)
    if (std::hypot(p.x, p.y) > kHoleRadius) points.push_back(p);
  Random random(7, 0);
  for (int i = 0; lined && i < 250; ++i) {  // 2 mm spacing over the tube's 7.9 cm by 1 cm
    const double a = 2 * M_PI * random.uniform(), z = -0.01 * random.uniform();
    Point q;
    q.getVector3fMap() = Eigen::Vector3f(float(kHoleRadius * std::cos(a)), float(kHoleRadius * std::sin(a)), float(z));
    q.getNormalVector3fMap() = Eigen::Vector3f(-float(std::cos(a)), -float(std::sin(a)), 0.0f);
    points.push_back(q);
  }
  CloudData out = fromCloud(points);
  out.fields.normals = true;
  return out;
}

std::size_t filledInsideTheHole(const RmlsResult& r) {
  std::size_t inside = 0;
  for (std::size_t i = r.cloud.size() - r.hole_points; i < r.cloud.size(); ++i)
    inside += std::hypot(r.cloud.cloud[i].x, r.cloud.cloud[i].y) < 0.01 && std::abs(r.cloud.cloud[i].z) < 0.002;
  return inside;
}

// A hole in the data is filled; an opening whose wall the sensors saw (a mug's handle, a hole
// drilled through a board) is not: that wall faces the candidates from all round, behind them.
TEST(Rmls, FillsAHoleButNotAnOpeningWhoseWallWasSeen) {
  const std::size_t hole_cells = std::size_t(M_PI * 0.01 * 0.01 / (0.005 * 0.005));  // 12 within 1 cm
  EXPECT_GE(filledInsideTheHole(resampleRmls(boardWithAHole(false), atStep5mm())), hole_cells * 3 / 4);
  EXPECT_EQ(filledInsideTheHole(resampleRmls(boardWithAHole(true), atStep5mm())), 0u);
}

TEST(Rmls, DoesNotGrowPastTheRimOfAPatch) {
  const auto plane = makePlanePatch(0.1);
  SurfaceSampling s;
  s.noise_stddev = 0.0005;
  const SampledSurface input = sampleSurface(*plane, s);
  RmlsParams p;
  p.step = 0.005;
  const RmlsResult r = resampleRmls(fromCloud(input.cloud), p);
  for (const Point& q : r.cloud.cloud) {
    EXPECT_LT(std::abs(q.x), 0.05 + 0.006);
    EXPECT_LT(std::abs(q.y), 0.05 + 0.006);
  }
}

TEST(Rmls, IsDeterministicForASeedWhateverTheThreads) {
  const auto cylinder = makeCylinder(0.04, 0.1);
  SurfaceSampling s;
  s.clustered_outliers = 0.3;
  const SampledSurface input = sampleSurface(*cylinder, s);
  RmlsParams p;
  p.threads = 1;
  const RmlsResult a = resampleRmls(fromCloud(input.cloud), p);
  p.threads = 2;
  const RmlsResult b = resampleRmls(fromCloud(input.cloud), p);
  ASSERT_EQ(a.cloud.size(), b.cloud.size());
  for (std::size_t i = 0; i < a.cloud.size(); ++i) ASSERT_EQ(a.cloud.cloud[i].getVector3fMap(), b.cloud.cloud[i].getVector3fMap());
}

TEST(Rmls, NormalsFollowTheSurface) {
  const auto sphere = makeSphere(0.08);
  const SampledSurface input = sampleSurface(*sphere, SurfaceSampling{});
  const RmlsResult r = resampleRmls(fromCloud(input.cloud), RmlsParams{});
  double sum = 0;
  for (const Point& q : r.cloud.cloud) {
    const double cosine = std::abs(q.getNormalVector3fMap().dot(q.getVector3fMap().normalized()));
    EXPECT_GT(cosine, 0.95);  // within 18 degrees everywhere (1 mm noise on 2 mm spacing)
    sum += cosine;
  }
  EXPECT_GT(sum / double(r.cloud.size()), 0.998);  // within about 3.6 degrees on average
}

// Two noisy 15 cm patches 3 mm apart (less than the noise's 3 sigmas, far less than the
// neighbourhood), the lower one's normals facing down when `thin_wall`, else up like the upper
// one's: a board seen from both sides, or a surface seen doubled from one side.
CloudData twoLayers(bool thin_wall) {
  const auto plane = makePlanePatch(0.15);
  CloudData out;
  for (unsigned layer = 0; layer < 2; ++layer) {
    SurfaceSampling s;
    s.seed = layer + 1;
    for (Point p : sampleSurface(*plane, s).cloud) {
      p.z += 0.003f * float(layer);
      p.normal_z = layer == 0 && thin_wall ? -1.0f : 1.0f;
      out.cloud.push_back(p);
    }
  }
  out = fromCloud(out.cloud);
  out.fields.normals = true;
  return out;
}

struct LayerFit {
  double rms_to_nearest = 0;  // metres: to the nearer of the two layers
  std::size_t lower = 0, upper = 0;  // points nearer the lower and the upper layer
};

LayerFit layerFit(const CloudData& resampled) {
  LayerFit f;
  for (const Point& q : resampled.cloud) {
    const double d = std::min(std::abs(double(q.z)), std::abs(double(q.z) - 0.003));
    f.rms_to_nearest += d * d;
    (q.z < 0.0015f ? f.lower : f.upper) += 1;
  }
  f.rms_to_nearest = std::sqrt(f.rms_to_nearest / double(std::max<std::size_t>(1, resampled.size())));
  return f;
}

// The two sides of a thin board face away from each other: each is resampled onto itself, as two
// surfaces, where without the normals' sides both land between them.
TEST(Rmls, KeepsTheTwoSidesOfAThinWallApartByTheirNormals) {
  const CloudData board = twoLayers(true);
  const double cells = (0.15 / 0.005) * (0.15 / 0.005);
  const LayerFit sides = layerFit(resampleRmls(board, atStep5mm()).cloud);
  EXPECT_LT(sides.rms_to_nearest, 0.0005);
  EXPECT_GT(double(sides.lower), 0.9 * cells);
  EXPECT_GT(double(sides.upper), 0.9 * cells);
  RmlsParams unoriented = atStep5mm();
  unoriented.normal_sides = false;
  EXPECT_GT(layerFit(resampleRmls(board, unoriented).cloud).rms_to_nearest, 0.001);
}

// Misregistered scans from one side show a surface doubled, both layers facing the same way: it
// becomes one surface between them, one point per cell.
TEST(Rmls, MakesOneSurfaceOfASurfaceSeenDoubled) {
  const RmlsResult r = resampleRmls(twoLayers(false), atStep5mm());
  const double cells = (0.15 / 0.005) * (0.15 / 0.005);
  EXPECT_LT(double(r.cloud.size()), 1.2 * cells);  // two surfaces would give twice the cells
  double sq = 0;
  for (const Point& q : r.cloud.cloud) sq += (double(q.z) - 0.0015) * (double(q.z) - 0.0015);
  EXPECT_LT(std::sqrt(sq / double(r.cloud.size())), 0.0005);  // within noise of the layers' middle
}

TEST(Rmls, RejectsBadParameters) {
  const SampledSurface input = sampleSurface(*makePlanePatch(0.05), SurfaceSampling{});
  RmlsParams p;
  p.step = 0;
  EXPECT_THROW(resampleRmls(fromCloud(input.cloud), p), InputError);
  p.step = 1e-9;
  EXPECT_THROW(resampleRmls(fromCloud(input.cloud), p), InputError);
}

}  // namespace
}  // namespace kitchenmap
