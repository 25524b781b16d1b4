# viren_grid: the grid layer below the algorithm modules (byte grids, index boxes, flood fill,
# Euclidean distance transform, binary morphology in mm). Segmentation, pathfinding and
# navigation link it; none of them links another only to get these.
add_library(viren_grid SHARED
  src/Grid.cpp src/FloodFill.cpp src/DistanceTransform.cpp src/BinaryMorphology.cpp src/LinearSampler.cpp
  include/viren/grid/Grid.h include/viren/grid/FloodFill.h include/viren/grid/DistanceTransform.h
  include/viren/grid/BinaryMorphology.h include/viren/grid/LinearSampler.h)
target_include_directories(viren_grid PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(viren_grid PUBLIC viren_core)
install(TARGETS viren_grid LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
