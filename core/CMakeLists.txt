# core: the point model, file formats, sessions, search, and the acquisition stage.
add_library(kitchenmap_core
  acquisition.cpp
  acquisition_job.cpp
  atomic_file.cpp
  cloud.cpp
  cloud_io.cpp
  color.cpp
  detail/cloud_builder.cpp
  detail/columns.cpp
  detail/kdtree.cpp
  features.cpp
  json_file.cpp
  knn.cpp
  line_of_sight.cpp
  matrix_io.cpp
  normals.cpp
  outlier_removal.cpp
  parallel.cpp
  pca_alignment.cpp
  pcd_io.cpp
  plane_projection.cpp
  ply_format.cpp
  ply_io.cpp
  polygon.cpp
  pose_json.cpp
  progress.cpp
  round_outline.cpp
  session.cpp
  voxel_reduction.cpp
  weighted_ransac.cpp
  xyz_io.cpp
)
target_include_directories(kitchenmap_core PUBLIC ${PROJECT_SOURCE_DIR} ${PCL_INCLUDE_DIRS})
target_compile_definitions(kitchenmap_core PUBLIC ${PCL_DEFINITIONS})
target_link_libraries(kitchenmap_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json pcl_common
  PRIVATE pcl_io OpenMP::OpenMP_CXX)
