# segmentation: environment modelling (Rusu et al., section IV): support surfaces, objects on them.
add_library(kitchenmap_segmentation support_surfaces.cpp tabletop_objects.cpp)
target_link_libraries(kitchenmap_segmentation PUBLIC kitchenmap_core PRIVATE OpenMP::OpenMP_CXX)
