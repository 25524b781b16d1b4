# viren_plugin_rendering: `viren-cli render` (the endoscopic and overview panes come later).
file(GLOB PLUGIN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
viren_add_plugin(NAME rendering
  SOURCES ${PLUGIN_SOURCES} rendering.json
  LIBS viren_rendering_logic viren_navigation_logic viren_core)
