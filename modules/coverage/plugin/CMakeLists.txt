# The coverage plugin, in parts so that tests link what they test (as the measurement plugin's):
# - viren_coverage_presenter: every *Presenter.cpp of the folder (what the panes share without
#   widgets: the live coverage of the flight, the unfolded views' state); QtCore/QtGui and the
#   logic only, tested without a display;
# - viren_coverage_ui: every *Pane.cpp and *Ui.cpp (the panes and their registration with the
#   workstation), linked by the GUI tests;
# - viren_plugin_coverage: the rest (the module entry point, `viren-cli coverage` and `unfold`).
file(GLOB COVERAGE_PRESENTER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Presenter.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/*Presenter.h)
file(GLOB COVERAGE_UI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Pane.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/*Pane.h ${CMAKE_CURRENT_SOURCE_DIR}/*Ui.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/*Ui.h)
file(GLOB COVERAGE_PLUGIN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
if(COVERAGE_PRESENTER_SOURCES OR COVERAGE_UI_SOURCES)
  list(REMOVE_ITEM COVERAGE_PLUGIN_SOURCES ${COVERAGE_PRESENTER_SOURCES} ${COVERAGE_UI_SOURCES})
endif()

set(COVERAGE_PLUGIN_LIBS viren_coverage_logic viren_surface_logic viren_pathfinding_logic
  viren_measurement_logic
  viren_core viren_ui Qt5::Gui Qt5::Widgets)
if(COVERAGE_PRESENTER_SOURCES)
  add_library(viren_coverage_presenter STATIC ${COVERAGE_PRESENTER_SOURCES})
  set_target_properties(viren_coverage_presenter PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(viren_coverage_presenter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(viren_coverage_presenter PUBLIC viren_coverage_logic
    viren_navigation_logic viren_core Qt5::Gui)
  list(PREPEND COVERAGE_PLUGIN_LIBS viren_coverage_presenter)
endif()
if(COVERAGE_UI_SOURCES)
  add_library(viren_coverage_ui STATIC ${COVERAGE_UI_SOURCES})
  set_target_properties(viren_coverage_ui PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(viren_coverage_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(viren_coverage_ui PUBLIC viren_coverage_logic viren_ui Qt5::Widgets)
  if(COVERAGE_PRESENTER_SOURCES)
    target_link_libraries(viren_coverage_ui PUBLIC viren_coverage_presenter)
  endif()
  list(PREPEND COVERAGE_PLUGIN_LIBS viren_coverage_ui)
endif()

viren_add_plugin(NAME coverage SOURCES ${COVERAGE_PLUGIN_SOURCES} coverage.json
  LIBS ${COVERAGE_PLUGIN_LIBS})
