# semantic_map: the semantic object map (formats.md section 2) and its exports.
add_library(kitchenmap_semantic_map map_document.cpp)
target_link_libraries(kitchenmap_semantic_map PUBLIC kitchenmap_segmentation nlohmann_json::nlohmann_json)
