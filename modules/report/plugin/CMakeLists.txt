# The report plugin: findings (marking, the Findings pane, markers), sessions in the workstation
# and `viren-cli session`, report export (`viren-cli report`, File > Export report).
# The findings in two parts, so that tests link what they test (as the measurement plugin's):
# - viren_report_findings_presenter: FindingsPresenter (marking, the pane's rows, edits and
#   deletion as undo steps, the categories), QtCore/QtGui and the logic only, tested headless;
# - viren_report_findings_ui: the Findings pane, the edit dialog, the slice markers, the
#   actions and the marking handler (FindingsUi).
add_library(viren_report_findings_presenter STATIC FindingsPresenter.cpp FindingsPresenter.h)
set_target_properties(viren_report_findings_presenter PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(viren_report_findings_presenter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(viren_report_findings_presenter PUBLIC viren_navigation_logic viren_core
  Qt5::Gui)

add_library(viren_report_findings_ui STATIC
  FindingsPane.cpp FindingsPane.h FindingDialog.cpp FindingDialog.h FindingsUi.cpp FindingsUi.h)
set_target_properties(viren_report_findings_ui PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(viren_report_findings_ui PUBLIC viren_report_findings_presenter viren_ui)

viren_add_plugin(NAME report
  SOURCES ReportModule.cpp ReportModule.h SessionCommand.cpp report.json
    ReportCommand.cpp ReportExport.h ReportExporter.cpp
  LIBS viren_report_findings_ui viren_report_logic viren_navigation_logic viren_pathfinding_logic
       viren_core viren_ui Qt5::Gui Qt5::Widgets)
