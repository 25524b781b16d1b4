# viren_pathfinding_logic: 3D thinning (reference sequential simple-point thinning; Ma-Sonka and the
# VirEn variant to come), skeleton graph, pruning and optimal path. No QtWidgets.
file(GLOB PATH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(viren_pathfinding_logic SHARED ${PATH_SOURCES})
target_include_directories(viren_pathfinding_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# viren_segmentation_logic: squaredDistanceTransform (lumen radius), floodFill, requireMask.
target_link_libraries(viren_pathfinding_logic PUBLIC viren_core viren_grid)
install(TARGETS viren_pathfinding_logic LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
