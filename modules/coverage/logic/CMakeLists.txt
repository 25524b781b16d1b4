# viren_coverage_logic: which part of the wall a fly-through has shown (the wall mesh, a
# z-buffered triangle-id buffer rendered from the endoscope camera, the seen map, the unseen
# patches and the path positions that see them best, the offscreen flight), and the unfolded
# (virtual dissection) views along the path. No Qt widgets; path frames from the navigation logic
# (the rotation-minimising frames the camera flies on).
file(GLOB COVERAGE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(viren_coverage_logic SHARED ${COVERAGE_SOURCES})
target_include_directories(viren_coverage_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(viren_coverage_logic PUBLIC viren_core viren_grid viren_navigation_logic
  PRIVATE viren_surface_logic Qt5::Core)
install(TARGETS viren_coverage_logic LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
