#include "registration/merge.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/cloud_io.h"
#include "core/normals.h"
#include "core/pose_json.h"
#include "core/progress.h"
#include "core/voxel_reduction.h"

namespace kitchenmap {
namespace fs = std::filesystem;
namespace {

struct Attempt {
  RegistrationResult result;
  std::size_t neighbour = 0;
  std::string contradiction;  // why a registration that converged was failed; empty otherwise
};

// The start of registering scan i onto scan j: the sensor poses when both are known, else the
// current estimate when scan i already has one, else none (the registration searches).
std::optional<Eigen::Matrix4d> startFor(const Session& session, std::size_t i, std::size_t j,
                                        const std::vector<Eigen::Isometry3d>& poses,
                                        const std::optional<Eigen::Isometry3d>& estimate_i) {
  const auto& pi = session.scans[i].sensor_pose;
  const auto& pj = session.scans[j].sensor_pose;
  if (pi && pj) return (pj->inverse() * *pi).matrix();
  if (estimate_i) return (poses[j].inverse() * *estimate_i).matrix();
  return std::nullopt;
}

// How scan i is registered onto scan j. With both sensor poses known the start is near and
// the pose graph weighs the priors, so the slide search and the settling are off: from sensor
// poses the search found slides that were not there (docs/benchmarks.md, issue 8). Without
// them, a pair in one front state has a least fitness of its own: what the sensors around saw
// can refute its placement (contradictionOf), which scans of the other state cannot.
RegistrationParams registrationParamsFor(const Session& session, std::size_t i, std::size_t j,
                                         const MergeParams& params) {
  RegistrationParams registration = params.registration;
  if (session.scans[i].sensor_pose && session.scans[j].sensor_pose) {
    registration.slide_search_share = 0;
    registration.settle_reach_in_voxels = 0;
  } else if (session.scans[i].state == session.scans[j].state) {
    registration.min_fitness = params.min_fitness_without_poses;
  }
  return registration;
}

RegistrationResult registerScanOnto(const Session& session, std::size_t i, std::size_t j,
                                    const std::vector<PreparedCloudPtr>& prepared, const MergeParams& params,
                                    const std::optional<Eigen::Matrix4d>& start) {
  return registerPrepared(*prepared[i], *prepared[j], registrationParamsFor(session, i, j, params), start);
}

std::size_t firstNeighbour(std::size_t i, const MergeParams& params) {
  return i > std::size_t(params.neighbours) ? i - std::size_t(params.neighbours) : 0;
}

// What contradicts placing scan i at `placement` (empty: nothing) among the placed scans around
// it (its neighbours and `target`): more than max_seen_through of its points where one of their
// sensors saw beyond them, or of theirs where its sensor did. A registration slid along a row of
// like units overlaps as well as the right one, but the sensors around looked through where it
// puts the scan (docs/benchmarks.md, issue 8). Only scans prepared as seen from their sensors
// tell (seenThroughAt); with every sensor pose known, none is.
std::string contradictionOf(const Session& session, std::size_t i, std::size_t target, const Eigen::Isometry3d& placement,
                            const std::vector<PreparedCloudPtr>& prepared, const std::vector<MergedScan>& merged,
                            const std::vector<Eigen::Isometry3d>& poses, const MergeParams& params) {
  std::vector<std::size_t> around{target};
  for (std::size_t j = firstNeighbour(i, params); j < i; ++j)
    if (j != target) around.push_back(j);
  for (const std::size_t j : around) {
    // A scan of the other front state saw the fronts that moved elsewhere: it cannot tell.
    if (merged[j].status != RegistrationStatus::Ok || session.scans[j].state != session.scans[i].state) continue;
    const double share = seenThroughAt(*prepared[i], *prepared[j], (poses[j].inverse() * placement).matrix());
    if (share > params.max_seen_through) {
      char figures[64];
      std::snprintf(figures, sizeof figures, "share seen through %.2f, limit %.2f", share, params.max_seen_through);
      return "registered onto " + session.scans[target].file + ", it contradicts what " + session.scans[j].file +
             "'s sensor saw: " + figures;
    }
  }
  return {};
}

// The registration of scan i onto scan j (placed, or at its sensor pose), failed where its
// placement contradicts what the sensors around saw.
Attempt registerPlacedScanOnto(const Session& session, std::size_t i, std::size_t j, const std::vector<PreparedCloudPtr>& prepared,
                               const std::vector<MergedScan>& merged, const std::vector<Eigen::Isometry3d>& poses,
                               const MergeParams& params, const std::optional<Eigen::Matrix4d>& start) {
  Attempt a{registerScanOnto(session, i, j, prepared, params, start), j, {}};
  if (a.result.status != RegistrationStatus::Ok) return a;
  a.contradiction = contradictionOf(session, i, j, poses[j] * Eigen::Isometry3d(a.result.transform), prepared, merged, poses, params);
  if (!a.contradiction.empty()) a.result.status = RegistrationStatus::Failed;
  return a;
}

// The scans that scan i is registered against first: its predecessors, nearest first. The first
// scan of a second pass (a state other than its predecessor's) without a sensor pose is also
// registered against the scans where the path began: the pass may have begun there again, far
// from its predecessors, and without a pose no loop closure can find those.
std::vector<std::size_t> neighboursOf(const Session& session, std::size_t i, const MergeParams& params) {
  std::vector<std::size_t> out;
  for (std::size_t j = i; j-- > firstNeighbour(i, params);) out.push_back(j);
  const bool new_pass = session.scans[i].state != session.scans[i - 1].state;
  if (new_pass && !session.scans[i].sensor_pose)
    for (std::size_t j = 0; j < std::min(firstNeighbour(i, params), std::size_t(params.neighbours)); ++j) out.push_back(j);
  return out;
}

// Scan i is registered onto the placed scans before it and, where both sensor poses are known,
// onto one left out too (it lies at its sensor pose): a scan that overlaps its predecessors too
// little would otherwise cut off every scan after it, and a later scan's registration can still
// join it to the model.
bool canRegisterOnto(const Session& session, const std::vector<MergedScan>& merged, std::size_t i, std::size_t j) {
  return merged[j].status == RegistrationStatus::Ok || (session.scans[i].sensor_pose && session.scans[j].sensor_pose);
}

// Registers scan i against its earlier neighbours; returns its edges and best attempt.
std::vector<Attempt> registerAgainstNeighbours(const Session& session, std::size_t i,
                                               const std::vector<PreparedCloudPtr>& prepared,
                                               const std::vector<MergedScan>& merged,
                                               const std::vector<Eigen::Isometry3d>& poses, const MergeParams& params,
                                               std::optional<Eigen::Isometry3d>& estimate_i) {
  std::vector<Attempt> attempts;
  for (const std::size_t j : neighboursOf(session, i, params)) {
    if (!canRegisterOnto(session, merged, i, j)) continue;
    const auto start = startFor(session, i, j, poses, estimate_i);
    // Once scan i is placed, a neighbour that it barely overlaps is not worth a registration.
    if (estimate_i && overlapAt(*prepared[i], *prepared[j], *start, params.registration) < params.min_start_overlap) continue;
    attempts.push_back(registerPlacedScanOnto(session, i, j, prepared, merged, poses, params, start));
    const RegistrationResult& r = attempts.back().result;
    if (r.status == RegistrationStatus::Ok && !estimate_i) estimate_i = poses[j] * Eigen::Isometry3d(r.transform);
  }
  return attempts;
}

bool triedOnto(const std::vector<Attempt>& attempts, std::size_t j) {
  return std::any_of(attempts.begin(), attempts.end(), [j](const Attempt& a) { return a.neighbour == j; });
}

// Once scan i is placed, the earlier scans beyond its neighbours that it overlaps most (a loop
// back to where the path began), at most `loop_closures` of them, registered from the estimate;
// none it was `tried` onto already.
std::vector<Attempt> closeLoops(const Session& session, std::size_t i, const std::vector<PreparedCloudPtr>& prepared,
                                const std::vector<MergedScan>& merged, const std::vector<Eigen::Isometry3d>& poses,
                                const MergeParams& params, const Eigen::Isometry3d& estimate_i,
                                const std::vector<Attempt>& tried) {
  const std::size_t end = firstNeighbour(i, params);
  std::vector<std::pair<double, std::size_t>> candidates;
  for (std::size_t j = 0; j < end; ++j) {
    if (merged[j].status != RegistrationStatus::Ok || triedOnto(tried, j)) continue;
    const double overlap = overlapAt(*prepared[i], *prepared[j], (poses[j].inverse() * estimate_i).matrix(), params.registration);
    if (overlap >= params.min_start_overlap) candidates.push_back({overlap, j});
  }
  std::sort(candidates.begin(), candidates.end(), std::greater<>());
  if (candidates.size() > std::size_t(params.loop_closures)) candidates.resize(std::size_t(params.loop_closures));
  std::vector<Attempt> attempts;
  for (const auto& [overlap, j] : candidates)
    attempts.push_back(registerPlacedScanOnto(session, i, j, prepared, merged, poses, params, (poses[j].inverse() * estimate_i).matrix()));
  return attempts;
}

// The first scan is the reference: its sensor pose, or the frame of the model.
MergedScan placeFirstScan(const Session& session, std::vector<Eigen::Isometry3d>& poses) {
  MergedScan m;
  m.entry = session.scans[0];
  m.status = RegistrationStatus::Ok;
  m.fitness = 1;
  poses[0] = session.scans[0].sensor_pose ? *session.scans[0].sensor_pose : Eigen::Isometry3d::Identity();
  return m;
}

bool isOk(const RegistrationResult& r) { return r.status == RegistrationStatus::Ok; }

// Why a scan without a placement is left out, from its best attempt.
std::string whyLeftOut(const Session& session, std::size_t i, const Attempt* best, const MergeParams& params) {
  if (!best) return "no scan before it was placed to register onto";
  if (!best->contradiction.empty()) return best->contradiction;
  char fitness[64];
  const double least = registrationParamsFor(session, i, best->neighbour, params).min_fitness;
  std::snprintf(fitness, sizeof fitness, "fitness %.2f, least %.2f", best->result.fitness, least);
  return "best registration onto " + session.scans[best->neighbour].file + ": " + statusName(best->result.status) + " (" + fitness + ")";
}

// Registers scan i against its neighbours and loop closures, adds the successful registrations
// to `edges`, and places it: at the first successful registration's pose, else at its sensor
// pose or its predecessor's (then it is left out of the model, with its best attempt's status).
// A left-out scan that it registered onto is joined to the model by that registration.
MergedScan placeScan(const Session& session, std::size_t i, const std::vector<PreparedCloudPtr>& prepared,
                     std::vector<MergedScan>& merged, const MergeParams& params,
                     std::vector<Eigen::Isometry3d>& poses, std::vector<PoseGraphEdge>& edges) {
  std::optional<Eigen::Isometry3d> estimate;
  std::vector<Attempt> attempts = registerAgainstNeighbours(session, i, prepared, merged, poses, params, estimate);
  const auto& sensor_pose = session.scans[i].sensor_pose;
  if (estimate || sensor_pose) {
    // Without an estimate yet, the scans beyond the neighbours are sought from the sensor pose:
    // a second pass (the open state) starts again where the path began, far from its predecessors.
    const bool placed = estimate.has_value();
    const std::vector<Attempt> loops = closeLoops(session, i, prepared, merged, poses, params, placed ? *estimate : *sensor_pose, attempts);
    for (const Attempt& a : loops)
      if (!estimate && isOk(a.result)) estimate = poses[a.neighbour] * Eigen::Isometry3d(a.result.transform);
    attempts.insert(attempts.end(), loops.begin(), loops.end());
  }
  MergedScan m;
  m.entry = session.scans[i];
  const Attempt* best = nullptr;
  for (const Attempt& a : attempts) {
    if (isOk(a.result)) edges.push_back({i, a.neighbour, Eigen::Isometry3d(a.result.transform), a.result.information});
    if (isOk(a.result) && merged[a.neighbour].status != RegistrationStatus::Ok) {
      MergedScan& joined = merged[a.neighbour];
      joined.status = RegistrationStatus::Ok;
      joined.fitness = a.result.fitness;
      joined.rmse = a.result.rmse;
      joined.why.clear();
    }
    if (!best || isOk(a.result) > isOk(best->result) ||
        (isOk(a.result) == isOk(best->result) && a.result.fitness > best->result.fitness))
      best = &a;
  }
  if (best) {
    m.status = estimate ? RegistrationStatus::Ok : best->result.status;
    m.fitness = best->result.fitness;
    m.rmse = best->result.rmse;
  }
  if (!estimate) m.why = whyLeftOut(session, i, best, params);
  poses[i] = estimate ? *estimate : (sensor_pose ? *sensor_pose : poses[i - 1]);
  return m;
}

// A scan as the model sees it: outliers removed, moved into the model frame and reduced to the
// model's voxels, each point's normal field holding the unit direction to its sensor (for
// orienting the model's normals once the scans are fused). The scan is read from its file again:
// holding every full-resolution scan through registration would cost far more memory.
CloudData scanInModel(const MergedScan& scan, const MergeParams& params) {
  CloudData data = removeOutliers(loadScan(scan.entry).data, params.registration);
  const Eigen::Matrix3f r = scan.pose.linear().cast<float>();
  const Eigen::Vector3f t = scan.pose.translation().cast<float>();
  for (Point& p : data.cloud) {
    p.getNormalVector3fMap() = -p.getVector3fMap().normalized();  // the sensor sits at the scan's origin
    p.getVector3fMap() = r * p.getVector3fMap() + t;
    p.getNormalVector3fMap() = r * p.getNormalVector3fMap();
  }
  data.fields.normals = true;
  return reduceToVoxelCentroids(data, VoxelParams{params.model_voxel});
}

// Normals and curvature of the fused model over `radius` (noisy scans need a wider
// neighbourhood than one scan's own points give), each turned towards the sensors that saw it.
void estimateModelNormals(Cloud& model, double radius, int threads) {
  std::vector<Eigen::Vector3f> towards_sensors(model.size());
  for (std::size_t i = 0; i < model.size(); ++i) towards_sensors[i] = model[i].getNormalVector3fMap();
  NormalParams normals;
  normals.radius = radius;
  normals.threads = threads;
  estimateNormals(model, normals);
  for (std::size_t i = 0; i < model.size(); ++i)
    if (model[i].getNormalVector3fMap().dot(towards_sensors[i]) < 0) model[i].getNormalVector3fMap() *= -1;
}

// The registered scans of one state fused into one cloud on the model's voxel grid (each scan
// already reduced on the same grid, so a voxel seen by several scans averages them), each point
// with the scans it came from.
std::optional<CloudData> fuseState(const std::vector<MergedScan>& scans, FrontState state, const MergeParams& params,
                                   Progress& progress) {
  Cloud all;
  std::vector<std::uint64_t> views;
  bool any = false, color = true;
  for (std::size_t k = 0; k < scans.size(); ++k) {
    const MergedScan& scan = scans[k];
    if (scan.status != RegistrationStatus::Ok || scan.entry.state != state) continue;
    const CloudData part = scanInModel(scan, params);
    color = color && part.fields.color;
    all += part.cloud;
    views.resize(all.size(), std::uint64_t(1) << (k % 64));
    any = true;
    progress.advance();
  }
  if (!any) return std::nullopt;
  CloudData data = fromCloud(all);
  data.views = std::move(views);
  data.fields.color = color;
  data.fields.normals = true;
  data = reduceToVoxelCentroids(data, VoxelParams{params.model_voxel});
  estimateModelNormals(data.cloud, params.model_normal_radius, params.registration.threads);
  data.fields.curvature = true;
  return data;
}

bool everyPoseKnown(const Session& session) {
  return std::all_of(session.scans.begin(), session.scans.end(), [](const ScanEntry& e) { return e.sensor_pose.has_value(); });
}

// The pose graph one state at a time: first the state of the first scan (the reference), from
// the registrations among its own scans, then the other state's scans with those poses held.
// A registration across the states sees fronts that moved; in one graph it would bend the
// closed model, where the fronts are found, towards the open one. `weights` are the first
// state's.
std::vector<Eigen::Isometry3d> optimiseStateByState(const Session& session, const std::vector<Eigen::Isometry3d>& initial,
                                                    const std::vector<PoseGraphEdge>& edges,
                                                    const std::vector<PosePrior>& priors, const PoseGraphParams& params,
                                                    PoseGraphWeights* weights) {
  const FrontState first = session.scans.front().state;
  const auto inFirst = [&](std::size_t i) { return session.scans[i].state == first; };
  std::vector<PoseGraphEdge> within, across;
  for (const PoseGraphEdge& e : edges) (inFirst(e.from) && inFirst(e.to) ? within : across).push_back(e);
  std::vector<PosePrior> first_priors, other_priors;
  for (const PosePrior& p : priors) (inFirst(p.scan) ? first_priors : other_priors).push_back(p);
  std::vector<Eigen::Isometry3d> poses = optimiseWeighedPoseGraph(initial, within, first_priors, params, weights);
  if (across.empty() && other_priors.empty()) return poses;
  std::vector<bool> held(initial.size());
  for (std::size_t i = 0; i < held.size(); ++i) held[i] = inFirst(i);
  return optimiseWeighedPoseGraph(poses, across, other_priors, params, nullptr, held);
}

// Registration and the pose graph: every scan's pose and status.
void registerScans(const Session& session, const MergeParams& params, MergeResult& result) {
  const std::size_t n = session.scans.size();
  std::vector<PreparedCloudPtr> prepared(n);
  std::vector<Eigen::Isometry3d> poses(n, Eigen::Isometry3d::Identity());
  std::vector<PoseGraphEdge> edges;
  std::vector<PosePrior> priors;
  // Each scan is cleaned of outliers once, then reduced for the registrations and, when the
  // edges are refined, on the finer voxel too.
  RegistrationParams cleaned = params.registration;
  cleaned.remove_outliers = false;
  const bool refined = params.edge_refinement.model_points > 0;
  std::vector<PreparedCloudPtr> fine_scans(n);
  RegistrationParams fine;
  // What each sensor saw (a session's scans are in their sensor frames) serves the slide
  // search, which only pairs without both sensor poses use.
  const bool slides_searched = !everyPoseKnown(session);
  Progress progress("merge", n);
  for (std::size_t i = 0; i < n; ++i) {
    const Scan scan = loadScan(session.scans[i]);
    if (i == 0) {
      result.voxel = chooseVoxel(scan.data, params.registration);
      if (refined) fine = fineRegistration(scan.data, cleaned, params.edge_refinement);
    }
    const CloudData data = removeOutliers(scan.data, params.registration);
    prepared[i] = prepareCloud(data, result.voxel, cleaned, Eigen::Vector3f::Zero(), slides_searched);
    if (refined) fine_scans[i] = prepareCloud(data, fine.voxel, fine);
    if (const auto& sensor_pose = session.scans[i].sensor_pose)
      priors.push_back({i, *sensor_pose, 1.0 / (params.prior_sigma * params.prior_sigma)});
    result.scans.push_back(i == 0 ? placeFirstScan(session, poses)
                                  : placeScan(session, i, prepared, result.scans, params, poses, edges));
    progress.advance();
  }
  poses = optimiseStateByState(session, poses, edges, priors, params.pose_graph, &result.weights);
  if (refined) {
    edges = refineEdges(fine_scans, poses, edges, fine);
    poses = optimiseStateByState(session, poses, edges, priors, params.pose_graph, &result.weights);
  }
  for (std::size_t i = 0; i < n; ++i) result.scans[i].pose = poses[i];
  result.edges = edges.size();
  result.world_frame = !priors.empty();
}

// Every scan at its sensor pose, as given.
void trustSensorPoses(const Session& session, MergeResult& result) {
  for (const ScanEntry& entry : session.scans) {
    MergedScan m;
    m.entry = entry;
    m.pose = *entry.sensor_pose;
    m.status = RegistrationStatus::Ok;
    m.fitness = 1;
    result.scans.push_back(m);
  }
  result.world_frame = true;
}

}  // namespace

MergeResult mergeSession(const Session& session, const MergeParams& params) {
  MergeResult result;
  const std::size_t n = session.scans.size();
  if (n == 0) return result;
  if (params.trust_poses && everyPoseKnown(session))
    trustSensorPoses(session, result);
  else
    registerScans(session, params, result);
  Progress fusing("fuse", n);
  std::optional<CloudData> closed = fuseState(result.scans, FrontState::Closed, params, fusing);
  result.open_model = fuseState(result.scans, FrontState::Open, params, fusing);
  if (closed) result.model = std::move(*closed);
  return result;
}

void writeMerge(const std::string& out_dir, const MergeResult& result) {
  ensureDirectory(out_dir);
  writeCloud((fs::path(out_dir) / "model.pcd").string(), result.model);
  if (result.open_model) writeCloud((fs::path(out_dir) / "model_open.pcd").string(), *result.open_model);
  nlohmann::json scans = nlohmann::json::array();
  for (const MergedScan& s : result.scans)
    scans.push_back({{"file", s.entry.file}, {"pose", poseToJson(s.pose)}, {"status", statusName(s.status)},
                     {"fitness", s.fitness}, {"rmse", s.rmse}});
  const nlohmann::json poses = {{"format", "kitchenmap-poses/1"},
                                {"frame", result.world_frame ? "world" : "scan_0"},
                                {"scans", scans}};
  writeFileAtomically((fs::path(out_dir) / "poses.json").string(), [&](std::ostream& out) { out << poses.dump(2) << '\n'; });
}

}  // namespace kitchenmap
