# viren_add_plugin(NAME <name> SOURCES ... LIBS ...)
# Builds a module plugin (a Qt plugin implementing viren::ModuleInterface) into the build tree's
# plugins/ folder and installs it into lib/viren/plugins. The plugin's JSON metadata lives beside
# its sources as <name>.json and is embedded by Q_PLUGIN_METADATA.
function(viren_add_plugin)
  cmake_parse_arguments(P "" "NAME" "SOURCES;LIBS" ${ARGN})
  set(target viren_plugin_${P_NAME})
  add_library(${target} MODULE ${P_SOURCES})
  target_link_libraries(${target} PRIVATE ${P_LIBS})
  set_target_properties(${target} PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${VIREN_PLUGIN_OUTPUT_DIR}
    OUTPUT_NAME viren_${P_NAME}
    PREFIX "lib"
    INSTALL_RPATH "$ORIGIN/../..")
  install(TARGETS ${target} LIBRARY DESTINATION ${VIREN_PLUGIN_INSTALL_DIR})
  set_property(GLOBAL APPEND PROPERTY VIREN_PLUGINS ${target})
endfunction()
