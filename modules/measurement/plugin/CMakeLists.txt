# The measurement plugin in parts, so that tests link what they test (as the pathfinding
# plugin's):
# - viren_measurement_presenter: what the analysis panes share (AnalysisPresenter: the path and
#   its lumen, the profile's background job, the position along the path, the cross-section and
#   the CPR); QtCore/QtGui and the logic only, no QtWidgets (tested without a display);
# - viren_measurement_ui: the Lumen profile (QtCharts), Cross-section and CPR panes and their
#   registration with the workstation;
# - viren_measurement_tools_presenter / viren_measurement_tools_ui: the same for the study's
#   measurements (MeasurementPresenter: what is drawn, the table's rows, placing and dragging as
#   single undo steps, tested headless; the slice tools, the overlays drawing the measurements in
#   every slice view, the Measurements pane, the markups item loader and saver);
# - viren_plugin_measurement: the module entry point, `viren-cli profile` / `cpr` / `markups`.
find_package(Qt5 5.15 REQUIRED COMPONENTS Charts)

add_library(viren_measurement_presenter STATIC AnalysisPresenter.cpp AnalysisPresenter.h)
set_target_properties(viren_measurement_presenter PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(viren_measurement_presenter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(viren_measurement_presenter PUBLIC viren_measurement_logic viren_core
  Qt5::Gui)

add_library(viren_measurement_ui STATIC
  ProfilePane.cpp ProfilePane.h CrossSectionPane.cpp CrossSectionPane.h CprPane.cpp CprPane.h
  AnalysisUi.cpp AnalysisUi.h WindowedImage.h)
set_target_properties(viren_measurement_ui PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(viren_measurement_ui PUBLIC viren_measurement_presenter viren_ui
  Qt5::Charts)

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
  LIBS viren_measurement_ui viren_measurement_tools_ui viren_measurement_logic viren_core
       viren_ui Qt5::Gui)
