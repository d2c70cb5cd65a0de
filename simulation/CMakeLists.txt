# simulation: surfaces and (later) scenes with known geometry, the ground truth of the benchmarks.
add_library(kitchenmap_simulation surfaces.cpp)
target_link_libraries(kitchenmap_simulation PUBLIC kitchenmap_core)
