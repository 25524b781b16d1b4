# The measurement plugin in parts, so that tests link what they test (as the pathfinding plugin):
# - viren_measurement_tools_presenter: the study's measurements as the workstation shows and edits
#   them (MeasurementPresenter: what is drawn, the table's rows, placing and dragging as single
#   undo steps); QtCore/QtGui and the logic only, no QtWidgets, tested without a display;
# - viren_measurement_tools_ui: the slice tools, the overlays drawing the measurements in every
#   slice view, the Measurements pane (registerMeasurementUi), the markups item loader and saver;
# - viren_plugin_measurement: the module entry point and `viren-cli profile` (cross-sections and
#   stenoses along a path), `viren-cli cpr` (curved planar reformation), `viren-cli markups`
#   (Slicer markups to CSV).
add_library(viren_measurement_tools_presenter STATIC
  MeasurementPresenter.cpp MeasurementPresenter.h)
set_target_properties(viren_measurement_tools_presenter PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(viren_measurement_tools_presenter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(viren_measurement_tools_presenter PUBLIC viren_measurement_logic
  viren_navigation_logic viren_core Qt5::Gui)

add_library(viren_measurement_tools_ui STATIC
  MeasurementTools.cpp MeasurementTools.h MeasurementOverlays.cpp MeasurementOverlays.h
  MeasurementPane.cpp MeasurementPane.h MeasurementUi.cpp MeasurementUi.h MarkupsItems.cpp
  MarkupsItems.h)
set_target_properties(viren_measurement_tools_ui PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(viren_measurement_tools_ui PUBLIC viren_measurement_tools_presenter
  viren_ui)

viren_add_plugin(NAME measurement
  SOURCES MeasurementModule.cpp MeasurementModule.h ProfileCommand.cpp CprCommand.cpp
          MarkupsCommand.cpp measurement.json
  LIBS viren_measurement_tools_ui viren_measurement_logic viren_core viren_ui Qt5::Gui)
