#include "classification/training.h"

#include <algorithm>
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
    out.push_back(sampleSurface(mesh, p.step, noise, random));
    ViewParams view = p.view;
    view.step = p.step;
    view.noise = noise;
    for (int v = 0; v < p.views; ++v) out.push_back(partialView(mesh, view, random));
  }
  return out;
}

}  // namespace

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

}  // namespace kitchenmap
