# viren_measurement_logic: cross-sections along a path (area, perimeter, Feret and inscribed
# diameters), the lumen profile and stenosis grading, curved planar reformation, measurement
# values (ruler, angle, curve, ROI statistics), segment statistics, Slicer markups JSON. No Qt
# widgets; path frames from the navigation logic (the frames the camera flies on).
file(GLOB MEASURE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(viren_measurement_logic SHARED ${MEASURE_SOURCES})
target_include_directories(viren_measurement_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(viren_measurement_logic PUBLIC viren_core viren_grid
  viren_navigation_logic viren_pathfinding_logic
  PRIVATE viren_surface_logic Qt5::Core)
install(TARGETS viren_measurement_logic LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
