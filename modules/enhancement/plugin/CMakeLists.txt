file(GLOB PLUGIN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
viren_add_plugin(NAME enhancement
  SOURCES ${PLUGIN_SOURCES} enhancement.json
  LIBS viren_enhancement_logic viren_core viren_ui)
