# viren_navigation_logic: the endoscope camera (position + quaternion, GLM), rotation-minimising
# frames along a path, autopilot, keyframes, guided and manual navigation with collision
# prevention. No Qt widgets, no VTK rendering.
file(GLOB NAV_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(viren_navigation_logic SHARED ${NAV_SOURCES})
target_include_directories(viren_navigation_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(viren_navigation_logic PUBLIC viren_core viren_grid)
install(TARGETS viren_navigation_logic LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
