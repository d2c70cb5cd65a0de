#include "classification/training.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include <omp.h>

#include "core/errors.h"
#include "core/progress.h"

namespace kitchenmap {
namespace fs = std::filesystem;

namespace {

// The point clouds sampled from one mesh: per noise level, the whole surface and the partial views.
std::vector<Cloud> samplesOfMesh(const sim::TriangleMesh& mesh, const SampleParams& p, std::uint64_t item) {
  std::vector<Cloud> out;
  Random random(p.seed, item);
  for (double noise : p.noise) {
    if (p.whole_surface) out.push_back(sampleSurface(mesh, p.step, noise, random));
    ViewParams view = p.view;
    view.step = p.step;
    view.noise = noise;
    for (int v = 0; v < p.views; ++v) {
      view.kept_share = keptShareBetween(p.min_kept_share, p.max_kept_share, random);
      out.push_back(partialView(mesh, view, random));
    }
  }
  return out;
}

}  // namespace

SampleParams cutOffViews(const SampleParams& sampling, int views, double min_kept_share) {
  SampleParams cut = sampling;
  cut.views = views;
  cut.whole_surface = false;
  cut.min_kept_share = min_kept_share;
  cut.max_kept_share = 1.0;
  return cut;
}

std::vector<MeshFile> findTrainingMeshes(const std::vector<std::string>& dirs) {
  std::vector<MeshFile> out;
  for (const std::string& dir : dirs) {
    if (!fs::is_directory(dir)) throw InputError(dir, "not a directory of <class>/ mesh folders");
    std::size_t found = 0;
    for (const auto& cls : fs::directory_iterator(dir)) {
      if (!cls.is_directory()) continue;
      for (const auto& file : fs::directory_iterator(cls.path()))
        if (file.is_regular_file() && sim::isMeshFile(file.path().string()))
          out.push_back({cls.path().filename().string(), file.path().string()}), ++found;
    }
    if (found == 0) throw InputError(dir, "no meshes (.obj, .ply, .off, .stl) in its class folders");
  }
  std::sort(out.begin(), out.end(), [](const MeshFile& a, const MeshFile& b) { return std::tie(a.cls, a.path) < std::tie(b.cls, b.path); });
  return out;
}

LabelledSet trainingSet(const std::vector<MeshFile>& meshes, const SampleParams& sampling, const FeatureParams& features,
                        int threads) {
  LabelledSet set;
  set.histograms = features.histograms();
  std::map<std::string, int> index;
  for (const MeshFile& m : meshes)
    if (!index.count(m.cls)) index[m.cls] = 0;
  for (auto& [cls, k] : index) k = int(set.classes.size()), set.classes.push_back(cls);
  // Read first, on this thread: a bad file is an InputError, which must not leave a parallel loop.
  std::vector<sim::TriangleMesh> loaded;
  for (const MeshFile& m : meshes) loaded.push_back(sim::readMeshStanding(m.path, sampling.normalisation));
  std::vector<std::vector<std::vector<double>>> per_mesh(meshes.size());
  Progress progress("samples", meshes.size());
#pragma omp parallel for schedule(dynamic) num_threads(threads > 0 ? threads : omp_get_max_threads())
  for (long i = 0; i < long(meshes.size()); ++i) {
    for (const Cloud& sample : samplesOfMesh(loaded[i], sampling, std::uint64_t(i)))
      per_mesh[i].push_back(objectFeatures(sample, features));
    progress.advance();
  }
  for (std::size_t i = 0; i < meshes.size(); ++i)
    for (auto& f : per_mesh[i]) {
      set.features.push_back(std::move(f));
      set.labels.push_back(index[meshes[i].cls]);
      set.groups.push_back(int(i));
    }
  return set;
}

bool isRoundMesh(const sim::TriangleMesh& mesh, const RoundOutlineParams& params) {
  const double sin_side = std::sin(params.side_angle * M_PI / 180);
  const double area_per_point = 0.005 * 0.005;
  std::vector<SidePoint> side;
  for (const Eigen::Vector3i& f : mesh.faces) {
    const sim::Face face = sim::faceOf(mesh, f);
    const double area = face.area();
    if (!(area > 0) || std::abs(face.cross.z()) >= sin_side * face.cross.norm()) continue;
    const Eigen::Vector3d centre = (face.a + face.b + face.c) / 3;
    const SidePoint p{centre.head<2>(), face.cross.head<2>().normalized(), centre.z()};
    side.insert(side.end(), std::max<std::size_t>(1, std::size_t(std::lround(area / area_per_point))), p);
  }
  return roundOutline(side, params).has_value();
}

std::vector<std::string> roundClasses(const std::vector<MeshFile>& meshes, const sim::MeshNormalisation& normalisation) {
  std::map<std::string, std::pair<int, int>> round_of;  // class -> (round meshes, meshes)
  for (const MeshFile& m : meshes) {
    auto& [round, all] = round_of[m.cls];
    round += isRoundMesh(sim::readMeshStanding(m.path, normalisation));
    ++all;
  }
  std::vector<std::string> out;
  for (const auto& [cls, count] : round_of)
    if (2 * count.first > count.second) out.push_back(cls);
  return out;
}

std::map<std::string, std::vector<double>> classHeights(const std::vector<MeshFile>& meshes,
                                                        const sim::MeshNormalisation& normalisation) {
  std::map<std::string, std::vector<double>> heights;
  for (const MeshFile& m : meshes) heights[m.cls].push_back(sim::bounds(sim::readMeshStanding(m.path, normalisation)).sizes().z());
  for (auto& [cls, h] : heights) std::sort(h.begin(), h.end());
  return heights;
}

}  // namespace kitchenmap
