// acquire: the acquisition stage over a whole session (the main job until the later stages land).
#include <cstdio>
#include <memory>

#include "apps/command.h"
#include "core/acquisition_job.h"

namespace kitchenmap::app {
namespace {

struct AcquireOptions {
  std::string session;
  std::string out;
  AcquisitionJobParams params;
  bool keep_outliers = false;
  CommonOptions common;
};

void printSummary(const std::vector<AcquiredSessionScan>& scans) {
  std::printf("%-28s %9s %9s %9s %9s %8s %8s  %s\n", "scan", "points", "finite", "outliers", "kept", "boundary", "edge", "initial pose");
  for (const AcquiredSessionScan& s : scans) {
    std::string pose = s.pose_source;
    if (s.pca_overlap >= 0) pose += " (overlap " + std::to_string(s.pca_overlap).substr(0, 5) + ")";
    std::printf("%-28s %9zu %9zu %9zu %9zu %8zu %8zu  %s\n", s.entry.file.c_str(), s.file_points, s.scan.input_points,
                s.scan.outliers_removed, s.scan.data.size(), countSet(s.scan.boundary), countSet(s.scan.edge), pose.c_str());
  }
}

}  // namespace

void addAcquireCommand(CLI::App& app, Run& run) {
  auto o = std::make_shared<AcquireOptions>();
  AcquisitionParams& a = o->params.acquisition;
  CLI::App* sub = app.add_subcommand("acquire", "Point-model acquisition of a session: outliers, normals, features, initial poses");
  sub->add_option("SESSION", o->session, "Session directory (default: the embedded demo session)");
  sub->add_option("-o,--out", o->out, "Output directory")->required();
  sub->add_flag("--keep-outliers", o->keep_outliers, "Skip statistical outlier removal");
  sub->add_option("--outlier-k", a.outliers.neighbours, "Outlier removal: neighbours per point")->capture_default_str();
  sub->add_option("--outlier-stddev", a.outliers.stddev_multiplier, "Outlier removal: d in mu + d * sigma")->capture_default_str();
  sub->add_option("--voxel", a.voxel_size, "Reduce to voxel centroids of this size in metres (0: no reduction)")->capture_default_str();
  sub->add_option("--normal-k", a.normals.neighbours, "Normals: neighbours per point")->capture_default_str();
  sub->add_option("--normal-radius", a.normals.radius, "Normals: radius in metres (> 0 replaces --normal-k)")->capture_default_str();
  sub->add_option("--boundary-k", a.boundary.neighbours, "Boundary points: neighbours looked at")->capture_default_str();
  sub->add_option("--boundary-angle", a.boundary.angle_threshold, "Boundary points: angle gap in radians")->capture_default_str();
  sub->add_option("--edge-stddev", a.edges.stddev_multiplier, "Edge points: d_F in mu + d_F * sigma of curvature")->capture_default_str();
  sub->add_option("--pca-overlap-distance", o->params.pca.overlap_distance, "PCA alignment: overlap distance in metres (0: automatic)")->capture_default_str();
  addCommonOptions(*sub, o->common);
  onChosen(*sub, o->common, run, [o] {
    AcquisitionParams& p = o->params.acquisition;
    p.remove_outliers = !o->keep_outliers;
    p.outliers.threads = p.normals.threads = p.boundary.threads = o->common.threads;
    const std::string dir = o->session.empty() ? defaultSessionDirectory() : o->session;
    const Session session = readSession(dir);
    const std::vector<AcquiredSessionScan> scans = acquireSession(session, o->params);
    writeAcquisition(o->out, session, scans);
    printSummary(scans);
    std::printf("wrote %s/acquisition.json and %zu clouds in %s/scans\n", o->out.c_str(), scans.size(), o->out.c_str());
    return static_cast<int>(kSuccess);
  });
}

}  // namespace kitchenmap::app
