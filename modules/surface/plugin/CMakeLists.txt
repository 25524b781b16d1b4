# viren_plugin_surface: `viren-cli surface` and, in the workstation, Tools > Surface > Export
# surface... (a dialog; the extraction runs as a background job).
file(GLOB PLUGIN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
viren_add_plugin(NAME surface
  SOURCES ${PLUGIN_SOURCES} surface.json
  LIBS viren_surface_logic viren_core viren_ui)
