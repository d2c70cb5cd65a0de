# Benchmark programs: this project and its peers (PCL) side by side in one run, printing ratios.
add_executable(bench_acquisition bench_acquisition.cpp)
target_compile_definitions(bench_acquisition PRIVATE KITCHENMAP_SHARED_DATA="${KITCHENMAP_SHARED_DATA}")
target_link_libraries(bench_acquisition PRIVATE kitchenmap_core pcl_filters pcl_features pcl_kdtree pcl_search OpenMP::OpenMP_CXX)

include(CGAL_Eigen3_support)
add_executable(bench_rmls bench_rmls.cpp)
target_compile_definitions(bench_rmls PRIVATE KITCHENMAP_SHARED_DATA="${KITCHENMAP_SHARED_DATA}")
target_link_libraries(bench_rmls PRIVATE kitchenmap_resampling kitchenmap_simulation pcl_surface pcl_search pcl_kdtree
  pcl_segmentation pcl_sample_consensus pcl_filters CGAL::CGAL CGAL::Eigen3_support)

add_executable(bench_registration bench_registration.cpp)
target_compile_definitions(bench_registration PRIVATE KITCHENMAP_SHARED_DATA="${KITCHENMAP_SHARED_DATA}")
target_link_libraries(bench_registration PRIVATE kitchenmap_registration kitchenmap_simulation kitchenmap_ground_truth pcl_registration
  pcl_features pcl_filters pcl_kdtree pcl_search)

add_executable(bench_merge bench_merge.cpp)
target_compile_definitions(bench_merge PRIVATE KITCHENMAP_SHARED_DATA="${KITCHENMAP_SHARED_DATA}")
target_link_libraries(bench_merge PRIVATE kitchenmap_registration kitchenmap_simulation kitchenmap_ground_truth)

add_executable(bench_segmentation bench_segmentation.cpp)
target_link_libraries(bench_segmentation PRIVATE kitchenmap_semantic_map kitchenmap_registration kitchenmap_simulation
  pcl_segmentation pcl_sample_consensus)

add_executable(bench_classification bench_classification.cpp)
target_compile_definitions(bench_classification PRIVATE KITCHENMAP_SHARED_DATA="${KITCHENMAP_SHARED_DATA}" KITCHENMAP_DATA_DIR="${KITCHENMAP_DATA}")
target_link_libraries(bench_classification PRIVATE kitchenmap_classification kitchenmap_segmentation pcl_features pcl_search pcl_kdtree)

add_executable(bench_map bench_map.cpp)
target_compile_definitions(bench_map PRIVATE KITCHENMAP_DATA_DIR="${KITCHENMAP_DATA}")
target_link_libraries(bench_map PRIVATE kitchenmap_semantic_map kitchenmap_simulation)
