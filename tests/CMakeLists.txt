# GoogleTest suites, one executable per module, mirroring the source folders.
include(GoogleTest)

add_library(kitchenmap_test_support STATIC support/test_support.cpp)
target_include_directories(kitchenmap_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(kitchenmap_test_support PUBLIC
  KITCHENMAP_SHARED_DATA="${KITCHENMAP_SHARED_DATA}"
  KITCHENMAP_DATA_DIR="${KITCHENMAP_DATA}")
target_link_libraries(kitchenmap_test_support PUBLIC kitchenmap_core GTest::gtest)

add_executable(test_core
  core/test_acquisition.cpp
  core/test_cloud_io.cpp
  core/test_bad_input.cpp
  core/test_features.cpp
  core/test_knn.cpp
  core/test_line_of_sight.cpp
  core/test_matrix_io.cpp
  core/test_normals.cpp
  core/test_outlier_removal.cpp
  core/test_pca_alignment.cpp
  core/test_plane_projection.cpp
  core/test_round_outline.cpp
  core/test_session.cpp
  core/test_statistics.cpp
  core/test_voxel_reduction.cpp
  core/test_weighted_ransac.cpp
)
target_link_libraries(test_core PRIVATE kitchenmap_test_support GTest::gtest_main
  pcl_filters pcl_features pcl_kdtree pcl_search)
gtest_discover_tests(test_core DISCOVERY_TIMEOUT 60)

add_executable(test_resampling resampling/test_rmls.cpp)
target_link_libraries(test_resampling PRIVATE kitchenmap_test_support kitchenmap_resampling kitchenmap_simulation GTest::gtest_main
  pcl_surface pcl_search pcl_kdtree)
gtest_discover_tests(test_resampling DISCOVERY_TIMEOUT 60)

add_executable(test_apps apps/test_cli.cpp)
target_compile_definitions(test_apps PRIVATE KITCHENMAP_EXE="$<TARGET_FILE:kitchenmap>")
target_link_libraries(test_apps PRIVATE kitchenmap_test_support GTest::gtest_main)
add_dependencies(test_apps kitchenmap)
gtest_discover_tests(test_apps DISCOVERY_TIMEOUT 60)

add_executable(test_registration registration/test_merge.cpp registration/test_registration.cpp)
target_link_libraries(test_registration PRIVATE kitchenmap_test_support kitchenmap_ground_truth kitchenmap_registration
  kitchenmap_simulation GTest::gtest_main)
gtest_discover_tests(test_registration DISCOVERY_TIMEOUT 60)

add_executable(test_simulation simulation/test_simulation.cpp simulation/test_meshes.cpp)
target_link_libraries(test_simulation PRIVATE kitchenmap_test_support kitchenmap_simulation GTest::gtest_main)
gtest_discover_tests(test_simulation DISCOVERY_TIMEOUT 60)

add_executable(test_classification classification/test_classification.cpp classification/test_known_object.cpp)
target_link_libraries(test_classification PRIVATE kitchenmap_test_support kitchenmap_classification GTest::gtest_main)
gtest_discover_tests(test_classification DISCOVERY_TIMEOUT 60)

add_executable(test_semantic_map semantic_map/test_map_job.cpp semantic_map/test_map_reader.cpp)
target_link_libraries(test_semantic_map PRIVATE kitchenmap_test_support kitchenmap_semantic_map kitchenmap_simulation GTest::gtest_main)
gtest_discover_tests(test_semantic_map DISCOVERY_TIMEOUT 60)

add_executable(test_segmentation segmentation/test_concave_outline.cpp segmentation/test_fronts.cpp segmentation/test_obstacles.cpp segmentation/test_segmentation.cpp
  segmentation/test_tabletop_objects.cpp)
target_link_libraries(test_segmentation PRIVATE kitchenmap_test_support kitchenmap_semantic_map kitchenmap_registration
  kitchenmap_simulation GTest::gtest_main)
gtest_discover_tests(test_segmentation DISCOVERY_TIMEOUT 60)
