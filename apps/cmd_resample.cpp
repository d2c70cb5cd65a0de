// resample: robust moving least squares (RMLS).
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "core/cloud_io.h"
#include "resampling/rmls.h"

namespace kitchenmap::app {
namespace {

struct ResampleOptions {
  std::string in, out;
  bool json = false;
  bool no_fill_holes = false, unoriented_normals = false;
  RmlsParams rmls;
  CommonOptions common;
};

}  // namespace

void addResampleCommand(CLI::App& app, Run& run) {
  auto o = std::make_shared<ResampleOptions>();
  RmlsParams& p = o->rmls;
  CLI::App* sub = app.add_subcommand("resample", "Robust moving least squares: smooth, fill holes, even density");
  sub->add_option("IN", o->in, "Input cloud (.pcd, .ply, .xyz)")->required();
  sub->add_option("OUT", o->out, "Output cloud (.pcd or .ply), written atomically")->required();
  sub->add_option("--step", p.step, "Output grid step in metres (below the point spacing upsamples)")->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--radius", p.radius, "Neighbourhood radius in metres (0: 3 h from the data)")->capture_default_str();
  sub->add_option("--order", p.polynomial_order, "Polynomial order of the local surface (0, 1, 2)")->capture_default_str()->check(CLI::Range(0, 2));
  sub->add_flag("--no-fill-holes", o->no_fill_holes, "Do not fill holes");
  sub->add_flag("--unoriented-normals", o->unoriented_normals,
                "The input's normals do not face the sensors: do not fit the two sides of thin walls apart by their sign");
  sub->add_option("--max-hole-steps", p.max_hole_steps, "Widest hole to fill, in steps")->capture_default_str();
  sub->add_option("--hole-angle-gap", p.hole_angle_gap, "Largest angle gap (radians) around a filled point")->capture_default_str();
  sub->add_option("--inlier-distance", p.inlier_distance, "WRANSAC inlier band in metres (0: h / 2)")->capture_default_str();
  sub->add_option("--band-cap", p.band_cap_in_typical,
                  "WRANSAC band at most this many times the cloud's median band (0: no cap, for noise that varies widely)")->capture_default_str();
  sub->add_option("--weight-stddev", p.weight_stddev_multiplier, "k in h = mu + k sigma")->capture_default_str();
  sub->add_option("--min-density-share", p.min_density_share,
                  "Drop guesses with fewer neighbours than a surface of this share of the median density gives (0: off)")->capture_default_str();
  sub->add_flag("--json", o->json, "Print one JSON object on stdout");
  addCommonOptions(*sub, o->common);
  onChosen(*sub, o->common, run, [o] {
    o->rmls.fill_holes = !o->no_fill_holes;
    o->rmls.normal_sides = !o->unoriented_normals;
    o->rmls.seed = o->common.seed;
    o->rmls.threads = o->common.threads;
    const CloudData in = readCloud(o->in);
    const RmlsResult r = resampleRmls(in, o->rmls);
    writeCloud(o->out, r.cloud);
    const nlohmann::json j = {{"input_points", in.size()}, {"points", r.cloud.size()}, {"grid_points", r.grid_points},
                              {"hole_points", r.hole_points}, {"merged", r.merged}, {"dropped", r.dropped}, {"unbacked", r.unbacked}, {"h", r.h},
                              {"radius", r.radius}, {"inlier_distance", r.inlier_distance}};
    printFigures(j, o->json);
    return static_cast<int>(kSuccess);
  });
}

}  // namespace kitchenmap::app
