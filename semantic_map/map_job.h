#pragma once
// The end-to-end job (`kitchenmap map`): a recorded session registered into one model per front
// state (RMLS-resampled where configured), the environment modelled on it (tables, fronts and how they open, objects on tables),
// the objects classified with a trained model, and the semantic map with its exports.
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "classification/model_file.h"
#include "core/session.h"
#include "registration/merge.h"
#include "segmentation/environment.h"

namespace kitchenmap {

struct MapParams {
  MergeParams merge;
  EnvironmentParams environment;
  double model_resample_step = 0;     // metres: RMLS resampling of the fused models before environment modelling; 0: off
  std::string object_model;           // classifier model file; empty: objects stay "unknown"
  double object_resample_step = 0.005;  // metres: an object's points are RMLS-resampled before meshing; 0: off
  double obstacle_resolution = 0.05;  // metres: the OctoMap's leaf size
  std::uint64_t seed = 1;
  int threads = 0;
};

struct MapResult {
  MergeResult merged;                  // model and open_model in the map frame
  EnvironmentModel environment;
  std::vector<Ranking> object_classes;  // one per environment.objects (empty rankings without a model)
  nlohmann::json map;                   // semantic_map.json (formats.md section 2)
  std::vector<std::pair<std::string, double>> timings;  // stage, seconds
  std::vector<std::string> left_out;    // "file: status (why)" of the scans not merged
};

// `config`: the effective configuration, stored in the map's provenance. InputError when no scan
// could be registered at all.
MapResult buildMap(const Session& session, const MapParams& params, const nlohmann::json& config,
                   const std::string& session_name);

// OUT_DIR/semantic_map.json, model.pcd (label, instance), poses.json, obstacles.bt, kitchen.urdf,
// plan.svg, plan.png, report.md and meshes/ (a PLY per front, table, shelf and object). Written
// into a fresh directory beside OUT_DIR that then replaces it, so a failed run leaves a previous
// OUT_DIR as it was.
void writeMapOutputs(const std::string& out_dir, const MapResult& result, const MapParams& params);

}  // namespace kitchenmap
