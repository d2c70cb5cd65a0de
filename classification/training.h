#pragma once
// Training data from meshes (Rusu et al., section V): every mesh of DIR/<class>/ is normalised to
// stand upright in metres, sampled over its whole surface and seen in partial views from random
// viewpoints above the horizon, at several noise levels, and each sample's features computed as
// for a real scan's object.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "classification/classifiers.h"
#include "classification/mesh_sampling.h"
#include "classification/object_features.h"
#include "core/round_outline.h"
#include "simulation/mesh_io.h"

namespace kitchenmap {

struct MeshFile {
  std::string cls, path;
};

// Every mesh file (.obj, .ply, .off, .stl) in DIR/<class>/ for each directory, classes merged by
// folder name, sorted by class then path. InputError when a directory is missing or holds none.
std::vector<MeshFile> findTrainingMeshes(const std::vector<std::string>& dirs);

struct SampleParams {
  std::vector<double> noise = {0.0, 0.001, 0.003};  // metres: Gaussian noise sigmas, one sample set each
  int views = 3;                   // partial views per mesh and noise level
  bool whole_surface = true;       // plus one sample of the whole surface per noise level
  // The share of the object's height, from its foot, that each partial view keeps, drawn
  // uniformly from [min, max] (ViewParams::kept_share); below 1 the view's upper edge cuts the
  // object off.
  double min_kept_share = 1.0, max_kept_share = 1.0;
  double step = 0.004;             // metres between points
  ViewParams view;                 // distance and elevations of the partial views
  sim::MeshNormalisation normalisation;
  std::uint64_t seed = 1;
};

// The samples of views cut off at the top, for ObjectModel::top_out_of_view_classifier: `views`
// per mesh and noise level, each keeping a share of the height in [min_kept_share, 1], no whole
// surfaces.
SampleParams cutOffViews(const SampleParams& sampling, int views, double min_kept_share);

// The samples of the meshes with their features, class labels in the order of first appearance
// (sorted class names). Parallel over meshes; deterministic for the seed.
LabelledSet trainingSet(const std::vector<MeshFile>& meshes, const SampleParams& sampling, const FeatureParams& features,
                        int threads = 0);

// Whether a mesh standing upright is round (core/round_outline.h) over its side faces, each
// counted by its area: an object of its class seen by a noisy sensor has its axis found from the
// side seen (object_extent.h).
bool isRoundMesh(const sim::TriangleMesh& mesh, const RoundOutlineParams& params = {});

// The classes of which more than half the meshes are round, sorted.
std::vector<std::string> roundClasses(const std::vector<MeshFile>& meshes, const sim::MeshNormalisation& normalisation);

// Each class's mesh heights standing upright, metres, ascending (ObjectModel::class_heights).
std::map<std::string, std::vector<double>> classHeights(const std::vector<MeshFile>& meshes,
                                                        const sim::MeshNormalisation& normalisation);

}  // namespace kitchenmap
