// RMLS against PCL's MovingLeastSquares on surfaces of known geometry, side by side in one run:
// error to the true surface (RMS, 95th percentile), coverage within 2 steps, and time. RMLS gets
// the points with normals facing the sensor (withSensorNormals), and once more the points alone.
//
// Usage: kUsage below, which --help prints. The surfaces: the analytic plane, sphere and
// cylinder, then one real mesh per class from ../shared/data/meshes; --surface keeps the surfaces
// whose name contains NAME, --case the cases whose name does ("clean", "sparse", "clustered",
// "holes"), --seed draws other noise and outliers.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <pcl/ModelCoefficients.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <pcl/surface/mls.h>

#include <CGAL/Simple_cartesian.h>
#include <CGAL/jet_smooth_point_set.h>
#include <Eigen/Eigenvalues>

#include "bench/timing.h"
#include "bench/usage.h"
#include "core/cloud_io.h"

#include "core/normals.h"
#include "resampling/rmls.h"
#include "simulation/mesh_io.h"
#include "simulation/mesh_surface.h"
#include "simulation/surfaces.h"

namespace {
constexpr const char* kUsage =
    "build/bench/bench_rmls [--step S] [--repeats N] [--meshes-only] [--surface NAME] [--case NAME] [--seed N]\n"
    "build/bench/bench_rmls --real ../shared/data/real/table_scene_lms400.pcd [--step S]\n";

using namespace kitchenmap;
using bench::secondsOf;

Cloud pclMls(const Cloud& input, double radius, pcl::MovingLeastSquares<Point, Point>::UpsamplingMethod method, double step) {
  pcl::MovingLeastSquares<Point, Point> mls;
  mls.setInputCloud(input.makeShared());
  mls.setSearchMethod(pcl::search::KdTree<Point>::Ptr(new pcl::search::KdTree<Point>));
  mls.setSearchRadius(radius);
  mls.setPolynomialOrder(2);
  mls.setComputeNormals(true);
  mls.setNumberOfThreads(2);
  mls.setUpsamplingMethod(method);
  if (method == pcl::MovingLeastSquares<Point, Point>::SAMPLE_LOCAL_PLANE) {
    mls.setUpsamplingRadius(step);
    mls.setUpsamplingStepSize(step / 2);
  }
  if (method == pcl::MovingLeastSquares<Point, Point>::VOXEL_GRID_DILATION) {
    mls.setDilationVoxelSize(static_cast<float>(step));
    mls.setDilationIterations(2);
  }
  Cloud out;
  mls.process(out);
  return out;
}

// CGAL's jet smoothing (order-2 jet fitting, every point moved onto its jet), with the same
// neighbourhood radius and at most 64 neighbours.
Cloud cgalJetSmoothing(const Cloud& input, double radius) {
  using Point3 = CGAL::Simple_cartesian<double>::Point_3;
  std::vector<Point3> points;
  points.reserve(input.size());
  for (const Point& p : input) points.emplace_back(p.x, p.y, p.z);
  CGAL::jet_smooth_point_set<CGAL::Sequential_tag>(points, 64, CGAL::parameters::neighbor_radius(radius));
  Cloud out;
  for (const Point3& p : points) {
    Point q;
    q.x = static_cast<float>(p.x());
    q.y = static_cast<float>(p.y());
    q.z = static_cast<float>(p.z());
    out.push_back(q);
  }
  return out;
}

struct Row {
  const char* method;
  SurfaceError error;
  double seconds;
  std::size_t points;
};

void printRow(const Row& r) {
  std::printf("    %-30s rms %6.3f mm  p95 %6.3f mm  coverage %6.2f%%  points %7zu  %7.3f s\n", r.method, r.error.rms * 1e3,
              r.error.p95 * 1e3, 100 * r.error.coverage, r.points, r.seconds);
}

// The cloud with normals as a scan gives them: estimated from 20 neighbours and facing the
// sensor that saw each point, which lies on the side of the surface the point was sampled from
// (an outlier cluster's points face as the surface they float off; sparse outliers keep the
// estimate's own sign). PCL's MLS and CGAL's jet smoothing take the points alone.
CloudData withSensorNormals(const Cloud& sampled) {
  CloudData out = fromCloud(sampled);
  NormalParams normals;
  normals.neighbours = 20;
  normals.threads = 2;
  estimateNormals(out.cloud, normals);
  for (std::size_t i = 0; i < out.cloud.size(); ++i) {
    const Eigen::Vector3f facing = sampled[i].getNormalVector3fMap();
    Eigen::Vector3f n = out.cloud[i].getNormalVector3fMap();
    if (facing.allFinite() && n.dot(facing) < 0) out.cloud[i].getNormalVector3fMap() = -n;
  }
  out.fields.normals = true;
  return out;
}

void runCase(const AnalyticSurface& surface, const char* name, const SurfaceSampling& sampling, double step, int repeats) {
  const SampledSurface input = sampleSurface(surface, sampling);
  const std::vector<Eigen::Vector3d> reference = referencePoints(surface, 0.002, 11);
  const CloudData oriented = withSensorNormals(input.cloud);
  RmlsParams params;
  params.step = step;
  params.threads = 2;
  params.fill_holes = false;
  RmlsResult ours;
  double t_ours = 1e300, t_pcl = 1e300, t_holes = 1e300;
  Cloud theirs;
  for (int i = 0; i < repeats; ++i) {
    t_ours = std::min(t_ours, secondsOf([&] { ours = resampleRmls(oriented, params); }));
    t_pcl = std::min(t_pcl, secondsOf([&] { theirs = pclMls(input.cloud, ours.radius, pcl::MovingLeastSquares<Point, Point>::NONE, step); }));
  }
  params.fill_holes = true;
  RmlsResult filled;
  for (int i = 0; i < repeats; ++i) t_holes = std::min(t_holes, secondsOf([&] { filled = resampleRmls(oriented, params); }));
  RmlsResult xyz_only;
  const double t_xyz = secondsOf([&] { xyz_only = resampleRmls(fromCloud(input.cloud), params); });
  Cloud local_plane, dilation;
  const double t_local = secondsOf([&] { local_plane = pclMls(input.cloud, ours.radius, pcl::MovingLeastSquares<Point, Point>::SAMPLE_LOCAL_PLANE, step); });
  const double t_dilation = secondsOf([&] { dilation = pclMls(input.cloud, ours.radius, pcl::MovingLeastSquares<Point, Point>::VOXEL_GRID_DILATION, step); });
  Cloud jet;
  const double t_jet = secondsOf([&] { jet = cgalJetSmoothing(input.cloud, ours.radius); });
  const double coverage_distance = 2 * step;
  const Row rows[] = {
      {"input", measureAgainst(surface, input.cloud, reference, coverage_distance), 0, input.cloud.size()},
      {"RMLS (no hole filling)", measureAgainst(surface, ours.cloud.cloud, reference, coverage_distance), t_ours, ours.cloud.size()},
      {"RMLS", measureAgainst(surface, filled.cloud.cloud, reference, coverage_distance), t_holes, filled.cloud.size()},
      {"RMLS, xyz only (no normals)", measureAgainst(surface, xyz_only.cloud.cloud, reference, coverage_distance), t_xyz, xyz_only.cloud.size()},
      {"PCL MLS (no upsampling)", measureAgainst(surface, theirs, reference, coverage_distance), t_pcl, theirs.size()},
      {"PCL MLS SAMPLE_LOCAL_PLANE", measureAgainst(surface, local_plane, reference, coverage_distance), t_local, local_plane.size()},
      {"PCL MLS VOXEL_GRID_DILATION", measureAgainst(surface, dilation, reference, coverage_distance), t_dilation, dilation.size()},
      {"CGAL jet smoothing (1 thread)", measureAgainst(surface, jet, reference, coverage_distance), t_jet, jet.size()}};
  std::printf("  %s, %s (radius %.1f mm, h %.1f mm)\n", surface.name().c_str(), name, ours.radius * 1e3, ours.h * 1e3);
  for (const Row& r : rows) printRow(r);
  const double pcl_rms = rows[4].error.rms;
  std::printf("    ratios vs PCL MLS (no upsampling): rms %.3f (with hole filling %.3f, xyz only %.3f)  time (no hole filling) %.3f;  "
              "rms vs CGAL jet smoothing %.3f\n",
              rows[1].error.rms / pcl_rms, rows[2].error.rms / pcl_rms, rows[3].error.rms / pcl_rms, t_ours / t_pcl,
              rows[1].error.rms / rows[7].error.rms);
}

// The second largest plane of a scene (the first is the floor in a table scan), by PCL's RANSAC
// on a 1 cm voxel copy: (a, b, c, d).
Eigen::Vector4f secondPlane(const Cloud& scene) {
  pcl::VoxelGrid<Point> grid;
  grid.setInputCloud(scene.makeShared());
  grid.setLeafSize(0.01f, 0.01f, 0.01f);
  Cloud::Ptr rest(new Cloud);
  grid.filter(*rest);
  Eigen::Vector4f plane = Eigen::Vector4f::Zero();
  for (int k = 0; k < 2; ++k) {
    pcl::SACSegmentation<Point> seg;
    seg.setModelType(pcl::SACMODEL_PLANE);
    seg.setMethodType(pcl::SAC_RANSAC);
    seg.setDistanceThreshold(0.01);
    seg.setInputCloud(rest);
    pcl::PointIndices::Ptr inliers(new pcl::PointIndices);
    pcl::ModelCoefficients coefficients;
    seg.segment(*inliers, coefficients);
    plane = Eigen::Vector4f(coefficients.values[0], coefficients.values[1], coefficients.values[2], coefficients.values[3]);
    pcl::ExtractIndices<Point> extract;
    extract.setInputCloud(rest);
    extract.setIndices(inliers);
    extract.setNegative(true);
    Cloud::Ptr next(new Cloud);
    extract.filter(*next);
    rest = next;
  }
  return plane;
}

// RMS distance to their own least-squares plane of the points within 1 cm of `plane`.
double planarity(const Cloud& cloud, const Eigen::Vector4f& plane, std::size_t& count) {
  std::vector<Eigen::Vector3d> near;
  for (const Point& p : cloud)
    if (std::abs(plane.head<3>().dot(p.getVector3fMap()) + plane[3]) < 0.01f) near.push_back(p.getVector3fMap().cast<double>());
  count = near.size();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : near) mean += p;
  mean /= double(near.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : near) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov / double(near.size()));
  return std::sqrt(std::max(0.0, solver.eigenvalues()[0]));
}

// The real-data figure: the whole table scan resampled at `step`, and its table top's planarity.
void runTableScene(const std::string& path, double step) {
  const CloudData input = readCloud(path);
  RmlsParams params;
  params.step = step;
  params.threads = 2;
  RmlsResult ours;
  const double t_ours = secondsOf([&] { ours = resampleRmls(input, params); });
  Cloud theirs;
  const double t_pcl = secondsOf([&] { theirs = pclMls(input.cloud, ours.radius, pcl::MovingLeastSquares<Point, Point>::NONE, step); });
  const Eigen::Vector4f table = secondPlane(input.cloud);
  std::size_t n_in = 0, n_ours = 0, n_pcl = 0;
  const double before = planarity(input.cloud, table, n_in), after = planarity(ours.cloud.cloud, table, n_ours),
               pcl_after = planarity(theirs, table, n_pcl);
  std::printf("  %s (%zu points), step %.1f mm, radius %.1f mm\n", path.c_str(), input.size(), step * 1e3, ours.radius * 1e3);
  std::printf("    RMLS %7.3f s (%zu points, %zu from hole filling)  PCL MLS (no upsampling) %7.3f s  ratio %.3f\n", t_ours,
              ours.cloud.size(), ours.hole_points, t_pcl, t_ours / t_pcl);
  std::printf("    table top (%.3f %.3f %.3f %.3f) planarity: input %.3f mm (%zu points), RMLS %.3f mm (%zu), PCL MLS %.3f mm (%zu)\n",
              table[0], table[1], table[2], table[3], before * 1e3, n_in, after * 1e3, n_ours, pcl_after * 1e3, n_pcl);
}

}  // namespace

int main(int argc, char** argv) {
  if (kitchenmap::bench::printedUsage(argc, argv, kUsage)) return 0;
  double step = 0.005;
  int repeats = 3;
  std::string real;
  bool only_meshes = false;
  std::string only_surface, only_case;
  unsigned seed = 1;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--step") && i + 1 < argc) step = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc) repeats = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--real") && i + 1 < argc) real = argv[++i];
    else if (!std::strcmp(argv[i], "--meshes-only")) only_meshes = true;
    else if (!std::strcmp(argv[i], "--surface") && i + 1 < argc) only_surface = argv[++i];
    else if (!std::strcmp(argv[i], "--case") && i + 1 < argc) only_case = argv[++i];
    else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc) seed = static_cast<unsigned>(std::atoi(argv[++i]));
  }
  if (!real.empty()) {
    runTableScene(real, step);
    return 0;
  }
  std::vector<std::unique_ptr<AnalyticSurface>> surfaces;
  surfaces.push_back(makePlanePatch(0.3));
  surfaces.push_back(makeSphere(0.1));
  surfaces.push_back(makeCylinder(0.05, 0.2));
  // One real mesh per object class (../shared/data/meshes), as surfaces with known geometry.
  for (const char* cls : {"box", "can", "bottle", "bowl", "mug", "plate"}) {
    const std::filesystem::path dir = std::filesystem::path(KITCHENMAP_SHARED_DATA) / "meshes" / cls;
    if (!std::filesystem::is_directory(dir)) continue;
    for (const auto& entry : std::filesystem::directory_iterator(dir))
      if (entry.path().extension() == ".obj")
        surfaces.push_back(sim::makeMeshSurface(sim::readMeshStanding(entry.path().string()), std::string("mesh ") + cls));
  }
  struct Noise {
    const char* name;
    double noise, sparse, clustered;
    int holes;
  };
  const Noise cases[] = {{"clean, noise 2 mm", 0.002, 0, 0, 0},
                         {"noise 1 mm + 10% sparse outliers", 0.001, 0.10, 0, 0},
                         {"noise 1 mm + 30% clustered outliers", 0.001, 0, 0.30, 0},
                         {"noise 1 mm + 4 holes of 5 steps", 0.001, 0, 0, 4}};
  std::printf("step %.1f mm, spacing 2 mm, fastest of %d runs, 2 threads each\n", step * 1e3, repeats);
  for (const auto& surface : surfaces)
    for (const Noise& c : cases) {
      if (only_meshes && surface->name().rfind("mesh", 0) != 0) continue;
      if (surface->name().find(only_surface) == std::string::npos || std::string(c.name).find(only_case) == std::string::npos) continue;
      SurfaceSampling s;
      s.seed = seed;
      s.noise_stddev = c.noise;
      s.sparse_outliers = c.sparse;
      s.clustered_outliers = c.clustered;
      s.holes = c.holes;
      s.hole_diameter = 5 * step;
      runCase(*surface, c.name, s, step, repeats);
    }
  return 0;
}
