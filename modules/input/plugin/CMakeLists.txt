# The input plugin, in parts so that tests link what they test (as the coverage plugin's):
# - viren_input_service: every *Service.cpp of the folder (the devices, the profile and the
#   fixed-rate drive of the navigation, QtCore/QtGui only, tested without a display);
# - viren_input_ui: every *Dialog.cpp and *Ui.cpp (the Input settings dialog and the
#   registration with the workstation), linked by the GUI tests;
# - viren_plugin_input: the rest (the module entry point, `viren-cli input-devices` and
#   `hid-decode`).
file(GLOB INPUT_SERVICE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Service.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/*Service.h)
file(GLOB INPUT_UI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Dialog.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/*Dialog.h ${CMAKE_CURRENT_SOURCE_DIR}/*Ui.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/*Ui.h)
file(GLOB INPUT_PLUGIN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
if(INPUT_SERVICE_SOURCES OR INPUT_UI_SOURCES)
  list(REMOVE_ITEM INPUT_PLUGIN_SOURCES ${INPUT_SERVICE_SOURCES} ${INPUT_UI_SOURCES})
endif()

set(INPUT_PLUGIN_LIBS viren_input_logic viren_core viren_ui Qt5::Gui Qt5::Widgets)
if(INPUT_SERVICE_SOURCES)
  add_library(viren_input_service STATIC ${INPUT_SERVICE_SOURCES})
  set_target_properties(viren_input_service PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(viren_input_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(viren_input_service PUBLIC viren_input_logic viren_core Qt5::Gui)
  list(PREPEND INPUT_PLUGIN_LIBS viren_input_service)
endif()
if(INPUT_UI_SOURCES)
  add_library(viren_input_ui STATIC ${INPUT_UI_SOURCES})
  set_target_properties(viren_input_ui PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(viren_input_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(viren_input_ui PUBLIC viren_input_logic viren_ui Qt5::Widgets)
  if(INPUT_SERVICE_SOURCES)
    target_link_libraries(viren_input_ui PUBLIC viren_input_service)
  endif()
  list(PREPEND INPUT_PLUGIN_LIBS viren_input_ui)
endif()

viren_add_plugin(NAME input SOURCES ${INPUT_PLUGIN_SOURCES} input.json
  LIBS ${INPUT_PLUGIN_LIBS})
