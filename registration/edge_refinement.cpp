#include "registration/edge_refinement.h"

#include "core/progress.h"

namespace kitchenmap {

RegistrationParams fineRegistration(const CloudData& first_scan, const RegistrationParams& registration,
                                    const EdgeRefinementParams& params) {
  RegistrationParams fine = registration;
  fine.max_model_points = params.model_points;
  fine.voxel = chooseVoxel(first_scan, fine);
  fine.data_points = params.data_points;
  fine.reject_border_matches = true;
  fine.slide_search_share = 0;
  return fine;
}

std::vector<PoseGraphEdge> refineEdges(const std::vector<PreparedCloudPtr>& scans, const std::vector<Eigen::Isometry3d>& poses,
                                       std::vector<PoseGraphEdge> edges, const RegistrationParams& fine) {
  Progress progress("refine edges", edges.size());
  for (PoseGraphEdge& e : edges) {
    progress.advance();
    const Eigen::Matrix4d start = (poses[e.to].inverse() * poses[e.from]).matrix();
    const RegistrationResult r = registerPrepared(*scans[e.from], *scans[e.to], fine, start);
    if (r.status != RegistrationStatus::Ok) continue;
    e.relative = Eigen::Isometry3d(r.transform);
    e.information = r.information;
  }
  return edges;
}

}  // namespace kitchenmap
