file(GLOB PLUGIN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
viren_add_plugin(NAME segmentation
  SOURCES ${PLUGIN_SOURCES} segmentation.json
  LIBS viren_segmentation_logic viren_core viren_ui)
