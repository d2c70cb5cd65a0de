# registration: RnDICP (policies for correspondence, rejection, estimation), global alignment,
# the pairwise pipeline, and multi-view merging with a pose graph.
add_library(kitchenmap_registration
  correspondence.cpp
  edge_refinement.cpp
  estimation.cpp
  estimation_robust.cpp
  global_alignment.cpp
  icp.cpp
  merge.cpp
  pose_graph.cpp
  registration.cpp
  rejection.cpp
)
target_link_libraries(kitchenmap_registration
  PUBLIC kitchenmap_core
  PRIVATE Ceres::ceres PkgConfig::LZ4 pcl_features pcl_search pcl_kdtree OpenMP::OpenMP_CXX)
