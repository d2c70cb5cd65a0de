# segmentation: environment modelling (Rusu et al., section IV): support surfaces, fronts, walls, objects on the tables, obstacles.
add_library(kitchenmap_segmentation articulation.cpp clusters.cpp concave_outline.cpp concave_split.cpp environment.cpp flat_objects.cpp fronts.cpp line_segments.cpp object_extent.cpp obstacles.cpp plane_pieces.cpp support_surfaces.cpp tabletop_objects.cpp walls.cpp)
target_link_libraries(kitchenmap_segmentation PUBLIC kitchenmap_core PRIVATE CGAL::CGAL OpenMP::OpenMP_CXX)
