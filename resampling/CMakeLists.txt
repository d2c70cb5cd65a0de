# resampling: robust moving least squares (RMLS).
add_library(kitchenmap_resampling rmls.cpp)
target_link_libraries(kitchenmap_resampling PUBLIC kitchenmap_core PRIVATE OpenMP::OpenMP_CXX)
