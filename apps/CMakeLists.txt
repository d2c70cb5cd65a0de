# The kitchenmap command: argument parsing and printing only; the work is in the libraries.
add_executable(kitchenmap
  main.cpp
  command.cpp
  json_config.cpp
  cmd_acquire.cpp
  cmd_align.cpp
  cmd_cloud.cpp
  cmd_map.cpp
  cmd_merge.cpp
  cmd_objects.cpp
  cmd_register.cpp
  cmd_resample.cpp
  cmd_segment.cpp
  cmd_simulate.cpp
  environment_options.cpp
  registration_options.cpp
)
target_compile_definitions(kitchenmap PRIVATE KITCHENMAP_DATA_DIR="${KITCHENMAP_DATA}")
target_link_libraries(kitchenmap PRIVATE kitchenmap_core kitchenmap_registration kitchenmap_resampling kitchenmap_semantic_map kitchenmap_classification kitchenmap_simulation CLI11::CLI11)
