# viren_enhancement_logic: 2D (per slice, OpenCV) and 3D enhancement filters. No QtWidgets.
file(GLOB ENH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(viren_enhancement_logic SHARED ${ENH_SOURCES})
target_include_directories(viren_enhancement_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(viren_enhancement_logic PUBLIC viren_core PRIVATE opencv_core opencv_imgproc
  opencv_photo)
install(TARGETS viren_enhancement_logic LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
