// merge: multi-view registration of a session into one model (formats.md section 3).
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "apps/registration_options.h"
#include "registration/merge.h"

namespace kitchenmap::app {
namespace {

struct MergeOptions {
  std::string session, out;
  bool json = false;
  MergeParams merge;
  CommonOptions common;
};

}  // namespace

void addMergeCommand(CLI::App& app, Run& run) {
  auto o = std::make_shared<MergeOptions>();
  CLI::App* sub = app.add_subcommand("merge", "Registers all scans of a session into one model (OUT/model.pcd, OUT/poses.json); exit 3 when a scan could not be registered");
  sub->add_option("SESSION", o->session, "Session directory (session.json, or a folder of .pcd/.ply files)")->required();
  sub->add_option("-o,--out", o->out, "Output directory")->required();
  sub->add_option("--neighbours", o->merge.neighbours, "Earlier scans each scan is registered against")->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--loop-closures", o->merge.loop_closures, "Earlier, non-neighbouring scans each scan is also registered against when they overlap")->capture_default_str();
  sub->add_option("--max-seen-through", o->merge.max_seen_through,
                  "Without every sensor pose: a registration is failed where this share of the scan's points lies where a placed neighbour's sensor saw beyond them")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--model-voxel", o->merge.model_voxel, "Voxel of the fused model in metres")->capture_default_str();
  sub->add_option("--model-normal-radius", o->merge.model_normal_radius, "Neighbourhood radius of the fused model's normals in metres")->capture_default_str();
  sub->add_option("--prior-sigma", o->merge.prior_sigma,
                  "How far a known sensor pose may be off, in metres, where the pose graph cannot estimate it "
                  "(fewer than 3 registrations between known poses)")->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_flag("--trust-poses", o->merge.trust_poses, "When every scan has a sensor pose, fuse the scans at those poses without registering them");
  sub->add_flag("--json", o->json, "Print one JSON object on stdout");
  addRegistrationOptions(*sub, o->merge.registration);
  addEdgeRefinementOptions(*sub, o->merge.edge_refinement);
  addCommonOptions(*sub, o->common);
  onChosen(*sub, o->common, run, [o] {
    o->merge.registration.seed = o->common.seed;
    o->merge.registration.threads = o->common.threads;
    const Session session = readSession(o->session);
    const MergeResult r = mergeSession(session, o->merge);
    writeMerge(o->out, r);
    std::size_t ok = 0;
    nlohmann::json statuses = nlohmann::json::array();
    for (const MergedScan& s : r.scans) {
      ok += s.status == RegistrationStatus::Ok;
      statuses.push_back(statusName(s.status));
      if (s.status != RegistrationStatus::Ok && !o->common.quiet)
        std::fprintf(stderr, "kitchenmap: %s: registration %s (%s), left out of the model\n", s.entry.path.c_str(),
                     statusName(s.status), s.why.c_str());
    }
    printFigures({{"scans", r.scans.size()}, {"merged", ok}, {"edges", r.edges}, {"model_points", r.model.size()},
                  {"voxel", r.voxel}, {"statuses", statuses}, {"edge_variance_factor", r.weights.edge_variance_factor},
                  {"prior_sigma", r.weights.prior_sigma}},
                 o->json);
    return static_cast<int>(ok == r.scans.size() ? kSuccess : kNotSucceeded);
  });
}

}  // namespace kitchenmap::app
