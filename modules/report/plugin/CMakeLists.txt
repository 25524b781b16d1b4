# The report plugin: findings (marking, the Findings pane, markers), sessions in the workstation
# and `viren-cli session`, report export (`viren-cli report`, File > Export report).
viren_add_plugin(NAME report
  SOURCES ReportModule.cpp ReportModule.h SessionCommand.cpp report.json
  LIBS viren_report_logic viren_navigation_logic viren_pathfinding_logic viren_core viren_ui
       Qt5::Gui)
