# viren_report_logic: the reading's report (its content from a study or a session, HTML with
# embedded images, PDF, DICOM Encapsulated PDF and Secondary Capture) and the batch session
# builder. QtGui (QTextDocument, QPdfWriter, QImage), never QtWidgets.
file(GLOB REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(viren_report_logic SHARED ${REPORT_SOURCES})
target_include_directories(viren_report_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(viren_report_logic PUBLIC viren_core Qt5::Gui)
# The report's content and images: the lumen profile, the endoscopic view, a lumen prepared from
# the mask, the surface extracted from it, the overview rendered offscreen; DICOM through GDCM.
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel FiltersSources RenderingCore
             RenderingOpenGL2)
target_link_libraries(viren_report_logic PUBLIC viren_measurement_logic
  PRIVATE viren_rendering_logic viren_pathfinding_logic viren_surface_logic viren_navigation_logic
          VTK::CommonCore VTK::CommonDataModel VTK::FiltersSources VTK::RenderingCore
          VTK::RenderingOpenGL2 gdcmMSFF gdcmDSED gdcmCommon)
vtk_module_autoinit(TARGETS viren_report_logic MODULES VTK::RenderingOpenGL2)
install(TARGETS viren_report_logic LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
