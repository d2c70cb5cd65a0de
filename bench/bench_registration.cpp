// Registration against PCL, side by side in one run, scored against exact ground truth.
//
// Usage: kUsage below, which --help prints.
//
// bunny:  bun045 -> bun000 (34 degrees apart) from the identity start: RnDICP's whole pipeline
//         (outlier removal, normals, reduction, initialisation, ICP) from the clouds as read, vs
//         PCL's IterativeClosestPointWithNormals (1 cm, 100 iterations, epsilon 1e-10, normals
//         from 15 neighbours computed beforehand and not timed). Errors against bun.conf.
// basin:  random starts (rotation up to 30/60/90 degrees about random axes through the centroid,
//         offset up to 10 cm) on bun045 -> bun000 and on two crops of fragment.pcd (~75%
//         overlap); success = rotation error < 1 degree and translation error < 5 mm.
// colour: the dominant plane of frag_115.ply flattened onto its fit (a flat textured surface),
//         two crops (~60% overlap), in-plane starts: nD (with colour) against 3D search.
// steps:  noisy camera views of simulated kitchens (448 x 336, 8 views, seeds 1-3; range noise
//         sigma 17 mm at 2.5 m), each view registered onto the one and the two before it from the
//         true step: how far the registration walks away from the truth. RnDICP with and without
//         its surface projection against PCL's IterativeClosestPointWithNormals on the same
//         voxel-reduced clouds (normals from 15 neighbours, max correspondence distance 5 voxels).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <pcl/features/normal_3d_omp.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>

#include "bench/timing.h"
#include "bench/usage.h"
#include "core/cloud_io.h"
#include "core/random.h"
#include "core/session.h"
#include "core/weighted_ransac.h"
#include "registration/registration.h"
#include "simulation/simulated_session.h"
#include "tests/support/ground_truth.h"

namespace {
constexpr const char* kUsage =
    "build/bench/bench_registration [--section bunny|basin|colour|steps|all] [--starts N] [--threads N]\n"
    "                               [--color-weight VOXELS_PER_CIELAB_UNIT] [--ours-only 1]\n"
    "                               [--basin-data bunny|fragment|both] [--pcl-voxel-factor F]\n";

using namespace kitchenmap;
using bench::fastestAlternating;

const std::string kData = KITCHENMAP_SHARED_DATA;

struct Pair {
  std::string name;
  CloudData source, target;
  Eigen::Matrix4d truth;  // source -> target
};

Pair bunnyPair() {
  const std::string dir = kData + "/registration/bunny/";
  auto poses = truth::readStanfordConf(dir + "bun.conf");
  return {"bunny bun045->bun000", readCloud(dir + "bun045.ply"), readCloud(dir + "bun000.ply"),
          (poses.at("bun000.ply").inverse() * poses.at("bun045.ply")).matrix()};
}

Eigen::Matrix4d aboutCentroid(const Eigen::Matrix4d& motion, const Cloud& cloud) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const Point& p : cloud) c += p.getVector3fMap().cast<double>();
  c /= double(cloud.size());
  Eigen::Matrix4d to = Eigen::Matrix4d::Identity(), back = Eigen::Matrix4d::Identity();
  to.topRightCorner<3, 1>() = -c;
  back.topRightCorner<3, 1>() = c;
  return back * motion * to;
}

// Normals for PCL's variants, from 15 neighbours, into a copy.
Cloud::Ptr withPclNormals(const Cloud& cloud, int threads) {
  Cloud::Ptr out = cloud.makeShared();
  pcl::NormalEstimationOMP<Point, Point> ne;
  ne.setInputCloud(out);
  ne.setKSearch(15);
  ne.setNumberOfThreads(unsigned(threads));
  ne.compute(*out);
  return out;
}

Cloud::Ptr pclVoxel(const Cloud& cloud, double leaf) {
  Cloud::Ptr out(new Cloud);
  pcl::VoxelGrid<Point> grid;
  grid.setInputCloud(cloud.makeShared());
  grid.setLeafSize(float(leaf), float(leaf), float(leaf));
  grid.filter(*out);
  return out;
}

template <typename Icp>
Eigen::Matrix4d runPcl(Icp& icp, const typename Icp::PointCloudSource::Ptr& source,
                       const typename Icp::PointCloudTarget::Ptr& target, double max_distance) {
  icp.setInputSource(source);
  icp.setInputTarget(target);
  icp.setMaxCorrespondenceDistance(max_distance);
  icp.setMaximumIterations(100);
  icp.setTransformationEpsilon(1e-10);
  typename Icp::PointCloudSource aligned;
  icp.align(aligned);
  return icp.getFinalTransformation().template cast<double>();
}

pcl::PointCloud<pcl::PointXYZ>::Ptr xyzOnly(const Cloud& cloud) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr out(new pcl::PointCloud<pcl::PointXYZ>);
  for (const Point& p : cloud) out->push_back({p.x, p.y, p.z});
  return out;
}

void bunnySection(const RegistrationParams& params) {
  const int threads = params.threads;
  const Pair pair = bunnyPair();
  const Cloud::Ptr source = withPclNormals(pair.source.cloud, threads), target = withPclNormals(pair.target.cloud, threads);
  RegistrationResult ours;
  Eigen::Matrix4d theirs;
  const auto [t_ours, t_pcl] = fastestAlternating(
      3, [&] { ours = registerClouds(pair.source, pair.target, params); },
      [&] {
        pcl::IterativeClosestPointWithNormals<Point, Point> icp;
        theirs = runPcl(icp, source, target, 0.01);
      });
  std::printf("%s from the identity start, %zu -> %zu points, %d threads\n", pair.name.c_str(), pair.source.size(),
              pair.target.size(), threads);
  std::printf("  RnDICP (whole pipeline, %s start)  %.3f s  rotation error %.4f deg  translation error %.3f mm  status %s\n",
              ours.initialisation.c_str(), t_ours, truth::rotationErrorDegrees(ours.transform, pair.truth),
              1000 * truth::translationError(ours.transform, pair.truth), statusName(ours.status));
  std::printf("  PCL ICP with normals (align only)  %.3f s  rotation error %.4f deg  translation error %.3f mm\n", t_pcl,
              truth::rotationErrorDegrees(theirs, pair.truth), 1000 * truth::translationError(theirs, pair.truth));
  std::printf("  time ratio ours/PCL %.3f\n", t_ours / t_pcl);
}

struct Method {
  std::string name;
  // Registers `source` onto `target` from the identity; returns source -> target.
  std::function<Eigen::Matrix4d(const CloudData& source, const CloudData& target)> run;
};

std::vector<Method> basinMethods(const RegistrationParams& base, double pcl_leaf, double pcl_max_distance) {
  const int threads = base.threads;
  auto ours = [base](InitialisationKind init) {
    return [base, init](const CloudData& s, const CloudData& t) {
      RegistrationParams p = base;
      p.initialisation = init;
      return registerClouds(s, t, p).transform;
    };
  };
  auto pcl_input = [=](const CloudData& c) { return withPclNormals(*pclVoxel(c.cloud, pcl_leaf), threads); };
  return {
      {"RnDICP with initialisation", ours(InitialisationKind::Auto)},
      {"RnDICP from identity", ours(InitialisationKind::None)},
      {"PCL ICP", [=](const CloudData& s, const CloudData& t) {
         pcl::IterativeClosestPoint<Point, Point> icp;
         return runPcl(icp, pcl_input(s), pcl_input(t), pcl_max_distance);
       }},
      {"PCL ICP with normals", [=](const CloudData& s, const CloudData& t) {
         pcl::IterativeClosestPointWithNormals<Point, Point> icp;
         return runPcl(icp, pcl_input(s), pcl_input(t), pcl_max_distance);
       }},
      {"PCL GICP", [=](const CloudData& s, const CloudData& t) {
         pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
         return runPcl(icp, xyzOnly(*pclVoxel(s.cloud, pcl_leaf)), xyzOnly(*pclVoxel(t.cloud, pcl_leaf)), pcl_max_distance);
       }},
  };
}

// `aligned`: the source already in the target frame. Each start moves it by a random motion M
// about its centroid, so the truth from the moved source is M^-1. PCL's variants get the clouds
// reduced to twice the voxel RnDICP chooses (at RnDICP's own voxel a 100-start run of the three
// PCL variants takes hours; the coarser input still resolves the 1 degree / 5 mm criterion) and
// `pcl_max_distance`.
struct BasinOptions {
  bool ours_only = false;
  std::string data = "both";
  double pcl_voxel_factor = 2;
};

void basinOf(const std::string& name, const CloudData& aligned, const CloudData& target, int starts,
             const RegistrationParams& base, double pcl_max_distance, const BasinOptions& options) {
  const double voxel = chooseVoxel(target, base);
  std::vector<Method> methods = basinMethods(base, options.pcl_voxel_factor * voxel, pcl_max_distance);
  if (options.ours_only) methods.resize(2);
  std::printf("%s: %d starts per level, success = rotation < 1 deg and translation < 5 mm\n"
              "  (RnDICP's voxel %.4f m; PCL: voxel %.4f m, max correspondence distance %.3f m, 100 iterations)\n",
              name.c_str(), starts, voxel, options.pcl_voxel_factor * voxel, pcl_max_distance);
  std::printf("  %-28s %8s %8s %8s %10s\n", "method", "30 deg", "60 deg", "90 deg", "s/trial");
  for (const Method& m : methods) {
    std::printf("  %-28s", m.name.c_str());
    double seconds = 0;
    for (double level : {30.0, 60.0, 90.0}) {
      int successes = 0;
      for (int i = 0; i < starts; ++i) {
        Random random(1000 + std::uint64_t(level), std::uint64_t(i));
        const Eigen::Matrix4d motion = aboutCentroid(truth::randomMotion(random, level, 0.10), aligned.cloud);
        CloudData moved = aligned;
        moved.cloud = truth::transformed(aligned.cloud, motion);
        Eigen::Matrix4d estimate;
        seconds += bench::secondsOf([&] { estimate = m.run(moved, target); });
        const Eigen::Matrix4d truth_t = motion.inverse();
        successes += truth::rotationErrorDegrees(estimate, truth_t) < 1.0 && truth::translationError(estimate, truth_t) < 0.005;
      }
      std::printf(" %7.0f%%", 100.0 * successes / starts);
      std::fflush(stdout);
    }
    std::printf(" %10.3f\n", seconds / (3.0 * starts));
  }
}

CloudData cropped(const CloudData& data, int axis, double from, double to) {
  CloudData out = fromCloud(truth::cropAlong(data.cloud, axis, from, to));
  out.fields = data.fields;  // keeps the colour
  return out;
}

void basinSection(int starts, const RegistrationParams& base, const BasinOptions& options) {
  if (options.data != "fragment") {
    const Pair bunny = bunnyPair();
    CloudData aligned = bunny.source;
    aligned.cloud = truth::transformed(bunny.source.cloud, bunny.truth);
    basinOf(bunny.name, aligned, bunny.target, starts, base, 0.02, options);
  }
  if (options.data != "bunny") {
    const CloudData fragment = readCloud(kData + "/real/open3d/fragment.pcd");
    basinOf("fragment.pcd crops x 0-0.8 -> 0.2-1.0", cropped(fragment, 0, 0.0, 0.8), cropped(fragment, 0, 0.2, 1.0), starts,
            base, 0.10, options);
  }
}

// The largest plane of `data` (WRANSAC, 5 mm band), its points projected onto it with their
// colour: a flat textured surface, where geometry cannot fix the in-plane motion.
CloudData flattenedDominantPlane(const CloudData& data, Eigen::Vector3d& normal) {
  std::vector<Eigen::Vector3d> points;
  for (const Point& p : data.cloud) points.push_back(p.getVector3fMap().cast<double>());
  const std::vector<double> weights(points.size(), 1.0);
  WeightedRansacParams params;
  params.inlier_distance = 0.005;
  params.max_iterations = 500;
  Random random(7, 0);
  const WeightedPlaneFit fit = fitPlaneWeightedRansac(points.data(), weights.data(), points.size(), params, random);
  normal = fit.normal;
  CloudData plane = selectPoints(data, fit.inliers);
  for (Point& p : plane.cloud) {
    const Eigen::Vector3d q = p.getVector3fMap().cast<double>();
    p.getVector3fMap() = (q - normal * normal.dot(q - fit.centroid)).cast<float>();
    p.getNormalVector3fMap() = normal.cast<float>();
  }
  return plane;
}

void colourSection(int starts, const RegistrationParams& base) {
  const CloudData fragment = readCloud(kData + "/real/open3d/frag_115.ply");
  Eigen::Vector3d normal;
  const CloudData plane = flattenedDominantPlane(fragment, normal);
  // Crop along the plane's longer in-plane extent: pick the axis least aligned with the normal.
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (std::abs(normal[a]) < std::abs(normal[axis])) axis = a;
  CloudData source = plane, target = plane;
  source.cloud = truth::cropAlong(plane.cloud, axis, 0.0, 0.8);
  target.cloud = truth::cropAlong(plane.cloud, axis, 0.2, 1.0);
  std::printf("frag_115.ply dominant plane flattened (%zu points, normal %.2f %.2f %.2f), crops 0-0.8 / 0.2-1.0 along axis %d;\n"
              "  in-plane starts: rotation about the normal up to 5 deg, in-plane offset up to 5 cm; %d starts\n",
              plane.size(), normal.x(), normal.y(), normal.z(), axis, starts);
  for (EstimatorKind estimator : {EstimatorKind::Svd, EstimatorKind::PointToPlane})
    for (CorrespondenceKind kind : {CorrespondenceKind::Feature, CorrespondenceKind::Point}) {
      int successes = 0;
      for (int i = 0; i < starts; ++i) {
        Random random(77, std::uint64_t(i));
        const double angle = (2 * random.uniform() - 1) * 5 * M_PI / 180;
        const Eigen::Vector3d u = normal.unitOrthogonal(), v = normal.cross(u);
        const double r = random.uniform() * 0.05, phi = 2 * M_PI * random.uniform();
        Eigen::Matrix4d motion = Eigen::Matrix4d::Identity();
        motion.topLeftCorner<3, 3>() = Eigen::AngleAxisd(angle, normal).toRotationMatrix();
        motion.topRightCorner<3, 1>() = r * (std::cos(phi) * u + std::sin(phi) * v);
        motion = aboutCentroid(motion, source.cloud);
        CloudData moved = source;
        moved.cloud = truth::transformed(source.cloud, motion);
        RegistrationParams p = base;
        p.correspondence = kind;
        p.estimator = estimator;
        p.initialisation = InitialisationKind::None;
        const RegistrationResult result = registerClouds(moved, target, p);
        const Eigen::Matrix4d truth_t = motion.inverse();
        successes += truth::rotationErrorDegrees(result.transform, truth_t) < 1.0 &&
                     truth::translationError(result.transform, truth_t) < 0.005;
      }
      std::printf("  %-34s %-15s success %3.0f%%\n",
                  kind == CorrespondenceKind::Feature ? "nD (xyz + CIELAB colour + normal)" : "3D (xyz only)",
                  estimator == EstimatorKind::Svd ? "svd" : "point-to-plane", 100.0 * successes / starts);
    }
}

// A registration of one step: source, target and the true source -> target.
struct Step {
  CloudData source, target;
  Eigen::Matrix4d truth;
};

std::vector<Step> simulatedSteps(std::uint64_t seed, const std::string& dir) {
  sim::SimulationParams sim;
  sim.sensor.columns = 448;
  sim.sensor.rows = 336;
  sim.views = 8;
  sim.seed = seed;
  sim::simulateSession(sim, dir);
  const Session session = readSession(dir);
  std::vector<CloudData> scans;
  for (const ScanEntry& e : session.scans) scans.push_back(loadScan(e).data);
  std::vector<Step> steps;
  for (std::size_t back = 1; back <= 2; ++back)
    for (std::size_t i = back; i < scans.size(); ++i) {
      const std::size_t j = i - back;
      steps.push_back({scans[i], scans[j], (session.scans[j].sensor_pose->inverse() * *session.scans[i].sensor_pose).matrix()});
    }
  return steps;
}

struct StepErrors {
  double rotation = 0, translation = 0, worst_translation = 0, seconds = 0;
  std::size_t count = 0;
  void add(const Eigen::Matrix4d& estimate, const Eigen::Matrix4d& truth_t, double s) {
    const double t = truth::translationError(estimate, truth_t);
    rotation += truth::rotationErrorDegrees(estimate, truth_t);
    translation += t;
    worst_translation = std::max(worst_translation, t);
    seconds += s;
    ++count;
  }
};

void printStepErrors(const char* name, const StepErrors& e, double reference_seconds) {
  const double n = double(std::max<std::size_t>(1, e.count));
  std::printf("  %-34s rotation mean %.3f deg  translation mean %.1f max %.1f mm  %.2f s/step  time ratio to PCL %.2f\n", name,
              e.rotation / n, 1000 * e.translation / n, 1000 * e.worst_translation, e.seconds / n, e.seconds / reference_seconds);
}

void stepsSection(const RegistrationParams& base) {
  const std::string root = (std::filesystem::temp_directory_path() / "kitchenmap_bench_registration").string();
  StepErrors thinned, noisy, pcl_icp;
  RegistrationParams without = base;
  without.surface_projection_passes = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    for (const Step& step : simulatedSteps(seed, root + "/" + std::to_string(seed))) {
      RegistrationResult r;
      double s = bench::secondsOf([&] { r = registerClouds(step.source, step.target, base, step.truth); });
      thinned.add(r.transform, step.truth, s);
      s = bench::secondsOf([&] { r = registerClouds(step.source, step.target, without, step.truth); });
      noisy.add(r.transform, step.truth, s);
      const double voxel = chooseVoxel(step.target, base);
      Eigen::Matrix4d theirs;
      s = bench::secondsOf([&] {
        const Cloud::Ptr source = withPclNormals(*pclVoxel(removeOutliers(step.source, base).cloud, voxel), base.threads);
        const Cloud::Ptr target = withPclNormals(*pclVoxel(removeOutliers(step.target, base).cloud, voxel), base.threads);
        pcl::IterativeClosestPointWithNormals<Point, Point> icp;
        icp.setInputSource(source);
        icp.setInputTarget(target);
        icp.setMaxCorrespondenceDistance(5 * voxel);
        icp.setMaximumIterations(100);
        icp.setTransformationEpsilon(1e-10);
        Cloud aligned;
        icp.align(aligned, step.truth.cast<float>());
        theirs = icp.getFinalTransformation().cast<double>();
      });
      pcl_icp.add(theirs, step.truth, s);
    }
    std::fflush(stdout);
  }
  std::filesystem::remove_all(root);
  std::printf("steps of simulated camera rows (448 x 336, 8 views, seeds 1-3), %zu registrations from the true step, %d threads\n",
              thinned.count, base.threads);
  printStepErrors("RnDICP (surfaces projected)", thinned, pcl_icp.seconds);
  printStepErrors("RnDICP (--surface-projection 0)", noisy, pcl_icp.seconds);
  printStepErrors("PCL ICP with normals", pcl_icp, pcl_icp.seconds);
}

}  // namespace

int main(int argc, char** argv) {
  if (kitchenmap::bench::printedUsage(argc, argv, kUsage)) return 0;
  std::string section = "all";
  int starts = 100;
  BasinOptions basin;
  RegistrationParams base;
  base.threads = 2;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--section")) section = argv[i + 1];
    else if (!std::strcmp(argv[i], "--starts")) starts = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--threads")) base.threads = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--ours-only")) basin.ours_only = std::atoi(argv[i + 1]) != 0;
    else if (!std::strcmp(argv[i], "--basin-data")) basin.data = argv[i + 1];
    else if (!std::strcmp(argv[i], "--pcl-voxel-factor")) basin.pcl_voxel_factor = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--color-weight")) base.color_weight_in_voxels = std::atof(argv[i + 1]);
  }
  if (section == "all" || section == "bunny") bunnySection(base);
  if (section == "all" || section == "colour") colourSection(starts, base);
  if (section == "all" || section == "basin") basinSection(starts, base, basin);
  if (section == "all" || section == "steps") stepsSection(base);
  return 0;
}
