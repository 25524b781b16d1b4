# viren_input_logic: 6-DOF input devices over hidapi (hidraw backend): the table of known
# devices and their report formats, the report decoder, enumeration with hot-plug and reading in
# background threads (DeviceManager), the axis processing (dead zone, sensitivity, response
# curve, invert, mapping, dominant axis) into a velocity command for the navigation, and input
# profiles as JSON. No Qt widgets; QtCore only for the JSON.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HIDAPI_HIDRAW REQUIRED IMPORTED_TARGET hidapi-hidraw)
file(GLOB INPUT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(viren_input_logic SHARED ${INPUT_SOURCES})
target_include_directories(viren_input_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(viren_input_logic PUBLIC viren_core viren_navigation_logic
  PRIVATE PkgConfig::HIDAPI_HIDRAW Qt5::Core Threads::Threads)
install(TARGETS viren_input_logic LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# The udev rule that lets the logged-in user open the devices' hidraw nodes (packaging/udev).
install(FILES ${PROJECT_SOURCE_DIR}/packaging/udev/70-viren-6dof.rules
  DESTINATION ${CMAKE_INSTALL_DATADIR}/viren/udev)
