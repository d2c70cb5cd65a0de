# simulation: analytic surfaces, procedural kitchenware and kitchens with known geometry, a
# ray-casting sensor model, simulated sessions with ground truth, and the scorer of maps against it.
add_library(kitchenmap_simulation
  evaluate.cpp
  kitchen.cpp
  kitchenware.cpp
  mesh.cpp
  mesh_io.cpp
  mesh_surface.cpp
  raycaster.cpp
  sensor.cpp
  simulated_session.cpp
  surfaces.cpp
)
target_link_libraries(kitchenmap_simulation PUBLIC kitchenmap_core PRIVATE CGAL::CGAL OpenMP::OpenMP_CXX)
