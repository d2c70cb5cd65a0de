# semantic_map: the semantic object map (formats.md section 2) and its exports.
find_package(octomap REQUIRED)
add_library(kitchenmap_semantic_map exports.cpp map_document.cpp map_job.cpp map_reader.cpp plan.cpp polygon_mesh.cpp)
target_include_directories(kitchenmap_semantic_map PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(kitchenmap_semantic_map PUBLIC kitchenmap_segmentation kitchenmap_registration kitchenmap_classification
  nlohmann_json::nlohmann_json PRIVATE kitchenmap_resampling CGAL::CGAL ${OCTOMAP_LIBRARIES} z)
