#include "apps/registration_options.h"

#include <map>

namespace kitchenmap::app {
namespace {

template <typename Enum>
CLI::Option* addChoice(CLI::App& sub, const std::string& name, Enum& value, const std::map<std::string, Enum>& choices,
                       const std::string& help) {
  CLI::Option* option = sub.add_option(name, value, help)->transform(CLI::CheckedTransformer(choices, CLI::ignore_case));
  // The default by name, as --print-config and --help show it (CLI11 would print the number).
  for (const auto& [key, choice] : choices)
    if (choice == value) option->default_str(key);
  return option;
}

}  // namespace

void addRegistrationOptions(CLI::App& sub, RegistrationParams& p) {
  const std::string g = "Registration";
  addChoice(sub, "--correspondence", p.correspondence, {{"3d", CorrespondenceKind::Point}, {"nd", CorrespondenceKind::Feature}},
            "Correspondence search: 3d (xyz) or nd (xyz + weighted colour, normal, curvature)")->group(g);
  addChoice(sub, "--rejection", p.rejection,
            {{"none", RejectionKind::None}, {"distance", RejectionKind::Distance}, {"statistical", RejectionKind::Statistical}},
            "Rejection of unlikely matches: none, distance, statistical (Zhang's adaptive threshold)")->group(g);
  sub.add_flag("--reject-border-matches", p.reject_border_matches,
               "Drop matches onto the target's boundary points (data beyond its border has no true match) before the rejection rule (always where the pose settles along the row afterwards)")->group(g);
  addChoice(sub, "--estimator", p.estimator,
            {{"svd", EstimatorKind::Svd}, {"point-to-plane", EstimatorKind::PointToPlane}, {"robust", EstimatorKind::RobustPointToPlane}},
            "Transform estimation: svd (point-to-point), point-to-plane, robust (Ceres, robust loss)")->group(g);
  addChoice(sub, "--loss", p.loss, {{"huber", RobustLoss::Huber}, {"cauchy", RobustLoss::Cauchy}},
            "Loss of the robust estimator")->group(g);
  addChoice(sub, "--initialisation", p.initialisation,
            {{"auto", InitialisationKind::Auto}, {"pca", InitialisationKind::Pca}, {"global", InitialisationKind::Global},
             {"none", InitialisationKind::None}},
            "Start when no pose is known: auto (PCA, then FPFH global alignment when poor), pca, global, none")->group(g);
  sub.add_option("--slide-search", p.slide_search_share, "After ICP, for scans in their sensor frames (merge, map; register --sensor-frames) without both sensor poses: search for a slide along the least fixed direction up to this share of the source's extent each way, told by what each sensor saw through (0: none)")->check(CLI::NonNegativeNumber)->capture_default_str()->group(g);
  sub.add_option("--min-slide", p.min_slide_in_voxels, "Slide search: from this far, in voxels (nearer is left to ICP)")->check(CLI::NonNegativeNumber)->capture_default_str()->group(g);
  sub.add_option("--seen-through-weight", p.seen_through_weight, "Slide search: a pose scores its overlap less this times the share of points the other sensor saw beyond")->check(CLI::NonNegativeNumber)->capture_default_str()->group(g);
  sub.add_option("--seen-through-tolerance", p.seen_through_tolerance_in_voxels, "Slide search: a point is seen through where the other sensor saw this far beyond it, in voxels")->check(CLI::PositiveNumber)->capture_default_str()->group(g);
  sub.add_option("--min-seen-through-drop", p.min_seen_through_drop, "Slide search: a shift replaces ICP's pose when its share seen through is this much smaller")->check(CLI::NonNegativeNumber)->capture_default_str()->group(g);
  sub.add_option("--settle-reach", p.settle_reach_in_voxels, "After the slide search, for the same scans: settle the pose along the least fixed direction, up to this many voxels each way, where the points each sensor saw of the other cloud lie nearest to it (ICP and the overlap draw a scan towards more overlap; 0: none)")->check(CLI::NonNegativeNumber)->capture_default_str()->group(g);
  sub.add_option("--voxel", p.voxel, "Resolution in metres: model reduction voxel, unit of the other distances (0: from the data)")->capture_default_str()->group(g);
  sub.add_option("--max-model-points", p.max_model_points, "Automatic voxel: coarsen until the model holds about this many points")->capture_default_str()->group(g);
  sub.add_option("--normal-neighbours", p.normal_neighbours, "Neighbours for normals and curvature")->capture_default_str()->group(g);
  sub.add_option("--surface-projection", p.surface_projection_passes, "Passes moving each reduced point onto its neighbours' plane (thins noisy surfaces; 0: none)")->check(CLI::NonNegativeNumber)->capture_default_str()->group(g);
  sub.add_option("--data-points", p.data_points, "Source points driving the iteration (feature points plus an even subset)")->capture_default_str()->group(g);
  sub.add_option("--feature-stddev", p.feature_stddev, "d_F: feature points have curvature above mean + d_F sigma")->capture_default_str()->group(g);
  sub.add_option("--color-weight", p.color_weight_in_voxels, "nD: voxels per CIELAB unit")->capture_default_str()->group(g);
  sub.add_option("--normal-weight", p.normal_weight_in_voxels, "nD: voxels per unit of normal difference")->capture_default_str()->group(g);
  sub.add_option("--curvature-weight", p.curvature_weight_in_voxels, "nD: voxels per unit of curvature")->capture_default_str()->group(g);
  sub.add_option("--max-distance", p.max_distance_in_voxels, "Distance rejection limit, in voxels")->capture_default_str()->group(g);
  sub.add_option("--loss-scale", p.loss_scale_in_voxels, "Robust loss scale, in voxels")->capture_default_str()->group(g);
  sub.add_option("--max-iterations", p.max_iterations, "ICP iterations at most")->capture_default_str()->group(g);
  sub.add_option("--rotation-epsilon", p.rotation_epsilon, "Converged when an iteration rotates less (radians) ...")->capture_default_str()->group(g);
  sub.add_option("--translation-epsilon", p.translation_epsilon_in_voxels, "... and moves less (voxels)")->capture_default_str()->group(g);
  sub.add_option("--inlier-distance", p.inlier_distance_in_voxels, "Fitness counts source points this close to the target, in voxels")->capture_default_str()->group(g);
  sub.add_option("--min-fitness", p.min_fitness, "Below this fitness the status is low_overlap (in a session, pairs of one front state without both sensor poses have --min-fitness-without-poses)")->capture_default_str()->group(g);
  sub.add_flag("!--keep-outliers", p.remove_outliers, "Skip the statistical outlier removal of step 1")->group(g);
}

namespace {

// The second pass over the pose graph's edges.
void addEdgeRefinementOptions(CLI::App& sub, EdgeRefinementParams& p) {
  const std::string g = "Registration";
  sub.add_option("--fine-points", p.model_points,
                 "Edge refinement: after the pose graph, each of its registrations is repeated from the graph's poses on "
                 "the scans reduced to about this many points, and the graph is solved again (0: none)")
      ->capture_default_str()->group(g);
  sub.add_option("--fine-data-points", p.data_points, "Edge refinement: source points driving each repeated registration")
      ->capture_default_str()->check(CLI::PositiveNumber)->group(g);
}

}  // namespace

void addMergeOptions(CLI::App& sub, MergeParams& p) {
  const std::string g = "Registration";
  sub.add_option("--neighbours", p.neighbours, "Earlier scans each scan is registered against")
      ->capture_default_str()->check(CLI::PositiveNumber)->group(g);
  sub.add_option("--loop-closures", p.loop_closures, "Earlier, non-neighbouring scans each scan is also registered against when they overlap")
      ->capture_default_str()->group(g);
  sub.add_option("--max-seen-through", p.max_seen_through,
                 "Without every sensor pose: a registration is failed where this share of the scan's points lies where a placed "
                 "neighbour's sensor saw beyond them")
      ->capture_default_str()->check(CLI::NonNegativeNumber)->group(g);
  sub.add_option("--min-fitness-without-poses", p.min_fitness_without_poses,
                 "The least fitness of a registration between scans of one front state that do not both have a sensor pose "
                 "(--min-fitness: the least of the others)")
      ->capture_default_str()->check(CLI::NonNegativeNumber)->group(g);
  sub.add_option("--prior-sigma", p.prior_sigma,
                 "How far a known sensor pose may be off, in metres, where the pose graph cannot estimate it "
                 "(fewer than 3 registrations between known poses)")
      ->capture_default_str()->check(CLI::PositiveNumber)->group(g);
  sub.add_flag("--trust-poses", p.trust_poses, "When every scan has a sensor pose, fuse the scans at those poses without registering them");
  sub.add_option("--model-voxel", p.model_voxel, "Voxel of the fused model in metres")->capture_default_str();
  sub.add_option("--model-normal-radius", p.model_normal_radius, "Neighbourhood radius of the fused model's normals in metres")
      ->capture_default_str();
  addRegistrationOptions(sub, p.registration);
  addEdgeRefinementOptions(sub, p.edge_refinement);
}

}  // namespace kitchenmap::app
