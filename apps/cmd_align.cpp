// align-pca: the PCA initial alignment of one cloud onto another.
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "core/cloud_io.h"
#include "core/matrix_io.h"
#include "core/pca_alignment.h"

namespace kitchenmap::app {
namespace {

struct AlignOptions {
  std::string source, target, out;
  bool json = false;
  PcaAlignmentParams pca;
  CommonOptions common;
};

}  // namespace

void addAlignPcaCommand(CLI::App& app, Run& run) {
  auto o = std::make_shared<AlignOptions>();
  CLI::App* sub = app.add_subcommand("align-pca", "Initial alignment of SRC onto TGT from principal axes (best of the proper sign choices)");
  sub->add_option("SRC", o->source, "Cloud to move")->required();
  sub->add_option("TGT", o->target, "Cloud to align to")->required();
  sub->add_option("--out", o->out, "Write the 4x4 transform (SRC -> TGT) to this file");
  sub->add_option("--overlap-distance", o->pca.overlap_distance, "Metres within which a point overlaps (0: 3x the target's point spacing)")->capture_default_str();
  sub->add_option("--score-points", o->pca.score_points, "Source points used to score each hypothesis")->capture_default_str();
  sub->add_flag("--json", o->json, "Print one JSON object on stdout");
  addCommonOptions(*sub, o->common);
  onChosen(*sub, o->common, run, [o] {
    const CloudData source = readCloud(o->source);
    const CloudData target = readCloud(o->target);
    const PcaAlignmentResult r = alignByPca(source.cloud, target.cloud, o->pca);
    if (!o->out.empty()) writeTransformFile(o->out, r.transform);
    if (o->json) {
      const nlohmann::json j = {{"transform", matrixJson(r.transform)}, {"overlap", r.overlap},
                                {"overlap_distance", r.overlap_distance}, {"hypothesis_overlaps", r.hypothesis_overlaps}};
      std::printf("%s\n", j.dump().c_str());
    } else {
      std::printf("%soverlap %.4f at %.4f m\n", formatTransform(r.transform).c_str(), r.overlap, r.overlap_distance);
    }
    return static_cast<int>(kSuccess);
  });
}

}  // namespace kitchenmap::app
