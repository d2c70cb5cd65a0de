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
  sub->add_flag("--json", o->json, "Print one JSON object on stdout");
  addMergeOptions(*sub, o->merge);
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
