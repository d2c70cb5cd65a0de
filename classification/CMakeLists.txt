# classification: object modelling (Rusu et al., section V): procedural and real meshes sampled
# as a sensor sees them, point-pair feature histograms, and classifiers (libsvm SVM, k-NN, naive
# Bayes) with their model file.
add_library(kitchenmap_classification
  classifiers.cpp
  known_object.cpp
  mesh_sampling.cpp
  model_file.cpp
  object_mesh.cpp
  object_features.cpp
  pair_features.cpp
  training.cpp
)
target_link_libraries(kitchenmap_classification PUBLIC kitchenmap_simulation nlohmann_json::nlohmann_json
  PRIVATE kitchenmap_registration kitchenmap_resampling svm CGAL::CGAL OpenMP::OpenMP_CXX)
