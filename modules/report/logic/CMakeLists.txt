# viren_report_logic: the reading's report (its content from a study or a session, HTML with
# embedded images, PDF, DICOM Encapsulated PDF and Secondary Capture) and the batch session
# builder. QtGui (QTextDocument, QPdfWriter, QImage), never QtWidgets.
file(GLOB REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(viren_report_logic SHARED ${REPORT_SOURCES})
target_include_directories(viren_report_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(viren_report_logic PUBLIC viren_core Qt5::Gui)
install(TARGETS viren_report_logic LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
