# The dicomnet plugin: `viren-cli db` (DbCommand.cpp), `viren-cli pacs` (PacsCommand.cpp), and in
# the workstation the DICOM browser pane, the PACS nodes dialog, imports dropped on the window
# and sending to a node (DicomBrowserUi).
# What the browser shows without widgets is its own library, so that tests link what they test
# (as the report plugin's findings presenter): viren_dicomnet_presenter - the patient / study /
# series tree, the filters as database filters and C-FIND queries, the drop rule, the PACS
# nodes' validation and settings, the series thumbnails (GDCM) - QtCore/QtGui and the logic.
set(DICOMNET_PRESENTER_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/BrowserModel.cpp ${CMAKE_CURRENT_SOURCE_DIR}/BrowserModel.h
  ${CMAKE_CURRENT_SOURCE_DIR}/PacsNodes.cpp ${CMAKE_CURRENT_SOURCE_DIR}/PacsNodes.h
  ${CMAKE_CURRENT_SOURCE_DIR}/Thumbnail.cpp ${CMAKE_CURRENT_SOURCE_DIR}/Thumbnail.h)
add_library(viren_dicomnet_presenter STATIC ${DICOMNET_PRESENTER_SOURCES})
set_target_properties(viren_dicomnet_presenter PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(viren_dicomnet_presenter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(viren_dicomnet_presenter PUBLIC viren_dicomnet_logic viren_core Qt5::Gui
  PRIVATE gdcmMSFF gdcmDSED gdcmCommon)

# The plugin: every other source of the folder (the module, the commands, the widgets).
file(GLOB DICOMNET_PLUGIN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
list(REMOVE_ITEM DICOMNET_PLUGIN_SOURCES ${DICOMNET_PRESENTER_SOURCES})
viren_add_plugin(NAME dicomnet
  SOURCES ${DICOMNET_PLUGIN_SOURCES} dicomnet.json
  LIBS viren_dicomnet_presenter viren_dicomnet_logic viren_core viren_ui Qt5::Gui Qt5::Widgets)
