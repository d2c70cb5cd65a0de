// Subcommands on single clouds: info, filter, normals, features, reduce.
#include <cstdio>
#include <limits>
#include <memory>

#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "core/cloud_io.h"
#include "core/features.h"
#include "core/normals.h"
#include "core/outlier_removal.h"
#include "core/voxel_reduction.h"

namespace kitchenmap::app {
namespace {

nlohmann::json cloudInfo(const std::string& path, const CloudData& d) {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
  for (const Point& p : d.cloud) {
    lo = lo.cwiseMin(p.getVector3fMap());
    hi = hi.cwiseMax(p.getVector3fMap());
  }
  return {{"file", path},
          {"points", d.filePointCount()},
          {"finite_points", d.size()},
          {"dropped_nonfinite", d.dropped_nonfinite},
          {"fields", d.file_fields},
          {"organized", d.height > 1},
          {"width", d.width},
          {"height", d.height},
          {"color", d.fields.color},
          {"normals", d.fields.normals},
          {"bounds", {{"min", {lo.x(), lo.y(), lo.z()}}, {"max", {hi.x(), hi.y(), hi.z()}}}}};
}

void printInfo(const nlohmann::json& j) {
  std::printf("file:           %s\n", j["file"].get<std::string>().c_str());
  std::printf("points:         %zu\n", j["points"].get<std::size_t>());
  std::printf("finite points:  %zu\n", j["finite_points"].get<std::size_t>());
  std::string fields;
  for (const auto& f : j["fields"]) fields += (fields.empty() ? "" : " ") + f.get<std::string>();
  std::printf("fields:         %s\n", fields.c_str());
  if (j["organized"].get<bool>())
    std::printf("organised:      %u x %u\n", j["width"].get<unsigned>(), j["height"].get<unsigned>());
  else
    std::printf("organised:      no\n");
  const auto& lo = j["bounds"]["min"];
  const auto& hi = j["bounds"]["max"];
  std::printf("bounds min:     %.4f %.4f %.4f\n", lo[0].get<double>(), lo[1].get<double>(), lo[2].get<double>());
  std::printf("bounds max:     %.4f %.4f %.4f\n", hi[0].get<double>(), hi[1].get<double>(), hi[2].get<double>());
}

struct CloudIo {
  std::string in, out;
  bool json = false;
  CommonOptions common;
};

CLI::App* addInOut(CLI::App& app, const char* name, const char* help, CloudIo& io) {
  CLI::App* sub = app.add_subcommand(name, help);
  sub->add_option("IN", io.in, "Input cloud (.pcd, .ply, .xyz)")->required();
  sub->add_option("OUT", io.out, "Output cloud (.pcd or .ply), written atomically")->required();
  sub->add_flag("--json", io.json, "Print one JSON object on stdout");
  addCommonOptions(*sub, io.common);
  return sub;
}

}  // namespace

void addInfoCommand(CLI::App& app, Run& run) {
  auto io = std::make_shared<CloudIo>();
  CLI::App* sub = app.add_subcommand("info", "Points, finite points, fields, organised size and bounds of a cloud");
  sub->add_option("CLOUD", io->in, "Point cloud (.pcd, .ply, .xyz)")->required();
  sub->add_flag("--json", io->json, "Print one JSON object on stdout");
  addCommonOptions(*sub, io->common);
  onChosen(*sub, io->common, run, [io] {
    const nlohmann::json j = cloudInfo(io->in, readCloud(io->in));
    if (io->json) std::printf("%s\n", j.dump().c_str());
    else printInfo(j);
    return static_cast<int>(kSuccess);
  });
}

void addFilterCommand(CLI::App& app, Run& run) {
  auto io = std::make_shared<CloudIo>();
  auto params = std::make_shared<OutlierRemovalParams>();
  CLI::App* sub = addInOut(app, "filter", "Statistical outlier removal (mean k-NN distance > mu + d * sigma)", *io);
  sub->add_option("--k", params->neighbours, "Neighbours per point, not counting the point itself")->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--stddev", params->stddev_multiplier, "d: standard deviations above the mean that make an outlier")->capture_default_str();
  onChosen(*sub, io->common, run, [io, params] {
    const CloudData in = readCloud(io->in);
    params->threads = io->common.threads;
    const OutlierRemovalResult r = findStatisticalOutliers(in.cloud, *params);
    writeCloud(io->out, selectPoints(in, r.inlier));
    printFigures({{"input_points", in.size()}, {"kept", r.kept}, {"removed", in.size() - r.kept},
                 {"mean_distance", r.mean_distance}, {"stddev", r.stddev}, {"threshold", r.threshold}}, io->json);
    return static_cast<int>(kSuccess);
  });
}

void addNormalsCommand(CLI::App& app, Run& run) {
  auto io = std::make_shared<CloudIo>();
  auto params = std::make_shared<NormalParams>();
  auto viewpoint = std::make_shared<std::string>("0,0,0");
  CLI::App* sub = addInOut(app, "normals", "Normals and curvature by local PCA, oriented to the viewpoint", *io);
  sub->add_option("--k", params->neighbours, "Neighbours per point (the point included)")->capture_default_str()->check(CLI::Range(3, 100000));
  sub->add_option("--radius", params->radius, "Neighbourhood radius in metres (> 0 replaces --k)")->capture_default_str();
  sub->add_option("--viewpoint", *viewpoint, "Sensor origin X,Y,Z in the cloud's frame")->capture_default_str();
  onChosen(*sub, io->common, run, [io, params, viewpoint] {
    params->viewpoint = parseVector3(*viewpoint, "--viewpoint");
    CloudData d = readCloud(io->in);
    params->threads = io->common.threads;
    estimateNormals(d.cloud, *params);
    d.fields.normals = d.fields.curvature = true;
    writeCloud(io->out, d);
    printFigures({{"points", d.size()}}, io->json);
    return static_cast<int>(kSuccess);
  });
}

void addFeaturesCommand(CLI::App& app, Run& run) {
  auto io = std::make_shared<CloudIo>();
  auto normals = std::make_shared<NormalParams>();
  auto boundary = std::make_shared<BoundaryParams>();
  auto edges = std::make_shared<EdgeParams>();
  CLI::App* sub = addInOut(app, "features", "Boundary and edge point flags (normals estimated when missing)", *io);
  sub->add_option("--normal-k", normals->neighbours, "Neighbours for normals, when the input has none")->capture_default_str();
  sub->add_option("--boundary-k", boundary->neighbours, "Neighbours looked at for the boundary test")->capture_default_str();
  sub->add_option("--boundary-angle", boundary->angle_threshold, "Angle gap (radians) that makes a boundary point")->capture_default_str();
  sub->add_option("--edge-stddev", edges->stddev_multiplier, "d_F: curvature above mean + d_F * stddev is an edge")->capture_default_str();
  onChosen(*sub, io->common, run, [io, normals, boundary, edges] {
    CloudData d = readCloud(io->in);
    if (!d.fields.normals || !d.fields.curvature) {
      normals->threads = io->common.threads;
      estimateNormals(d.cloud, *normals);
      d.fields.normals = d.fields.curvature = true;
    }
    boundary->threads = io->common.threads;
    const std::vector<bool> b = findBoundaryPoints(d.cloud, *boundary);
    const EdgeResult e = findEdgePoints(d.cloud, *edges);
    writeCloud(io->out, d, {{"boundary", {b.begin(), b.end()}}, {"edge", {e.edge.begin(), e.edge.end()}}});
    printFigures({{"points", d.size()}, {"boundary_points", countSet(b)}, {"edge_points", countSet(e.edge)},
                 {"edge_threshold", e.threshold}}, io->json);
    return static_cast<int>(kSuccess);
  });
}

void addReduceCommand(CLI::App& app, Run& run) {
  auto io = std::make_shared<CloudIo>();
  auto params = std::make_shared<VoxelParams>();
  CLI::App* sub = addInOut(app, "reduce", "Reduction to voxel centroids", *io);
  sub->add_option("--leaf", params->leaf_size, "Voxel edge in metres")->capture_default_str()->check(CLI::PositiveNumber);
  onChosen(*sub, io->common, run, [io, params] {
    const CloudData in = readCloud(io->in);
    const CloudData out = reduceToVoxelCentroids(in, *params);
    writeCloud(io->out, out);
    printFigures({{"input_points", in.size()}, {"points", out.size()}}, io->json);
    return static_cast<int>(kSuccess);
  });
}

}  // namespace kitchenmap::app
