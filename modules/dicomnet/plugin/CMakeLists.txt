# The dicomnet plugin: `viren-cli db` (DbCommand.cpp), `viren-cli pacs` (PacsCommand.cpp), and in
# the workstation the DICOM browser pane, the PACS nodes dialog, imports dropped on the window
# and sending to a node (DicomBrowserUi).
file(GLOB DICOMNET_PLUGIN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
viren_add_plugin(NAME dicomnet
  SOURCES ${DICOMNET_PLUGIN_SOURCES} dicomnet.json
  LIBS viren_dicomnet_logic viren_core viren_ui Qt5::Gui Qt5::Widgets)
