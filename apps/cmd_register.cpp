// register: RnDICP of one cloud onto another (formats.md section 3).
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "apps/registration_options.h"
#include "core/cloud_io.h"
#include "core/matrix_io.h"

namespace kitchenmap::app {
namespace {

struct RegisterOptions {
  std::string source, target, init, out;
  bool json = false;
  bool sensor_frames = false;
  RegistrationParams registration;
  CommonOptions common;
};

}  // namespace

void addRegisterCommand(CLI::App& app, Run& run) {
  auto o = std::make_shared<RegisterOptions>();
  CLI::App* sub = app.add_subcommand("register", "Registers SRC onto TGT (RnDICP); exit 3 when the status is not ok");
  sub->add_option("SRC", o->source, "Cloud to move")->required();
  sub->add_option("TGT", o->target, "Cloud to register onto")->required();
  sub->add_option("--init", o->init, "4x4 start transform (SRC -> TGT); without it the start is searched for");
  sub->add_option("--out", o->out, "Write the 4x4 result here, only when the status is ok");
  sub->add_flag("--json", o->json, "Print one JSON object on stdout");
  sub->add_flag("--sensor-frames", o->sensor_frames,
                "Both clouds are scans in their sensor's frame (sensor at the origin): enables the slide search");
  addRegistrationOptions(*sub, o->registration);
  addCommonOptions(*sub, o->common);
  onChosen(*sub, o->common, run, [o] {
    RegistrationParams& p = o->registration;
    p.seed = o->common.seed;
    p.threads = o->common.threads;
    std::optional<Eigen::Matrix4d> init;
    if (!o->init.empty()) init = readTransformFile(o->init);
    const CloudData source = readCloud(o->source);
    const CloudData target = readCloud(o->target);
    const RegistrationResult r = registerClouds(source, target, p, init, o->sensor_frames);
    const bool ok = r.status == RegistrationStatus::Ok;
    if (ok && !o->out.empty()) writeTransformFile(o->out, r.transform);
    if (o->json) {
      const nlohmann::json j = {{"status", statusName(r.status)}, {"fitness", r.fitness}, {"rmse", r.rmse},
                                {"iterations", r.iterations}, {"seconds", r.seconds}, {"transform", matrixJson(r.transform)},
                                {"initialisation", r.initialisation}, {"voxel", r.voxel}};
      std::printf("%s\n", j.dump().c_str());
    } else {
      std::printf("%sstatus %s fitness %.4f rmse %.6f iterations %d seconds %.3f initialisation %s\n",
                  formatTransform(r.transform).c_str(), statusName(r.status), r.fitness, r.rmse, r.iterations, r.seconds,
                  r.initialisation.c_str());
    }
    if (!ok && !o->common.quiet)
      std::fprintf(stderr, "kitchenmap: %s: registration %s (fitness %.3f)\n", o->source.c_str(), statusName(r.status), r.fitness);
    return static_cast<int>(ok ? kSuccess : kNotSucceeded);
  });
}

}  // namespace kitchenmap::app
