#pragma once
// Multi-view registration of a session (formats.md section 1) into one model: every scan is
// registered against up to `neighbours` scans before it (with the sensor poses as starts where
// known; the first scan of a second pass without one also against the first scans, where the
// path began) and against up to `loop_closures` earlier scans it overlaps once placed, and a
// registration that puts it where the placed neighbours' sensors saw through is failed (with
// both sensor poses known, a scan left out is still a target, and a later scan's registration
// onto it joins it to the model); the poses are
// refined jointly by a pose graph (first the state of the first scan, from its own scans' edges,
// then the other state's scans with those held; optionally its edges are then registered again,
// finer, and it is solved once more: edge_refinement.h), and the scans whose registration succeeded are
// fused, at full resolution and per front state, into one cloud each. Registrations per scan are bounded, so the cost grows linearly with the scans.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/session.h"
#include "registration/pose_graph.h"
#include "registration/registration.h"
#include "registration/edge_refinement.h"

namespace kitchenmap {

struct MergeParams {
  RegistrationParams registration;
  int neighbours = 3;           // scans before each one it is registered against
  int loop_closures = 2;        // earlier scans beyond the neighbours it is also registered against
  double min_start_overlap = 0.1;  // once a scan is placed, skip scans it overlaps less
  // A registration is failed where it puts more than this share of the scan's points where the
  // sensor of a placed neighbour saw beyond them (plus the share of theirs its sensor saw beyond;
  // only without every sensor pose known, when the scans keep what their sensors saw).
  double max_seen_through = 0.1;
  // The least fitness of a pair in one front state without both sensor poses (min_fitness is
  // the least of the others). Such a scan has no prior to place it when its registrations fail,
  // so it is left out; and the check above refutes a wrong pose from the views themselves.
  // Where both poses are known, a pair this low adds little to its priors but noise; across
  // front states the check cannot tell (docs/benchmarks.md, issue 8).
  double min_fitness_without_poses = 0.2;
  double model_voxel = 0.005;   // metres: the fused model's voxel (environment modelling works on it)
  double model_normal_radius = 0.03;  // metres: neighbourhood of the model's normals and curvature
  // Metres: how far a known sensor pose may be off. Its prior in the pose graph weighs 1 / sigma^2,
  // in the units of a registration's information (points over squared noise), until the pose
  // graph has measured both (optimiseWeighedPoseGraph).
  double prior_sigma = 0.05;
  PoseGraphParams pose_graph;
  EdgeRefinementParams edge_refinement;  // after the pose graph: its edges registered again, finer
  bool trust_poses = false;     // when every scan has a sensor pose: use them as they are, no registration
};

struct MergedScan {
  ScanEntry entry;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // scan frame -> model frame
  RegistrationStatus status = RegistrationStatus::Failed;  // ok: part of the model
  // Of its best registration against a neighbour, or of the later scan's that joined it (1, 0
  // for the reference).
  double fitness = 0, rmse = 0;
  std::string why;               // when not ok: why it was left out (one line)
};

struct MergeResult {
  // The registered scans of state closed (formats.md section 1) fused at full resolution: xyz,
  // colour where every merged scan has it, normals, curvature, and the scans behind each point
  // (`views`). Empty when none is closed.
  CloudData model;
  std::optional<CloudData> open_model;  // the same for the scans of state open, when there are any
  std::vector<MergedScan> scans;  // in session order
  std::size_t edges = 0;          // registrations in the pose graph
  PoseGraphWeights weights;       // how the pose graph weighed them against the sensor poses (first scan's state)
  double voxel = 0;               // the registration voxel (0 when the poses were trusted)
  bool world_frame = false;       // true: poses in the sensor poses' world frame; false: scan 0's frame
};

MergeResult mergeSession(const Session& session, const MergeParams& params);

// OUT_DIR/model.pcd and OUT_DIR/poses.json (formats.md section 2), plus OUT_DIR/model_open.pcd
// when the session has scans of state open; each written atomically.
void writeMerge(const std::string& out_dir, const MergeResult& result);

}  // namespace kitchenmap
