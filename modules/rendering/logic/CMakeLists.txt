# viren_rendering_logic: the endoscopic view by perspective GPU ray casting from inside the lumen
# (offscreen for the CLI and tests; the workstation pane shares EndoscopicVolume).
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel CommonTransforms
             ImagingCore RenderingCore RenderingOpenGL2 RenderingVolume RenderingVolumeOpenGL2 IOImage)
file(GLOB RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(viren_rendering_logic SHARED ${RENDER_SOURCES})
target_include_directories(viren_rendering_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(viren_rendering_logic PUBLIC viren_core viren_navigation_logic
  PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::CommonTransforms VTK::ImagingCore VTK::RenderingCore
          VTK::RenderingOpenGL2 VTK::RenderingVolume VTK::RenderingVolumeOpenGL2 VTK::IOImage
          opencv_core opencv_imgproc opencv_videoio)
vtk_module_autoinit(TARGETS viren_rendering_logic
  MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
install(TARGETS viren_rendering_logic LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
