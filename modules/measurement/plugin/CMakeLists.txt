# viren_plugin_measurement: `viren-cli profile` (cross-sections and stenoses along a path),
# `viren-cli cpr` (curved planar reformation), `viren-cli markups` (Slicer markups to CSV).
viren_add_plugin(NAME measurement
  SOURCES MeasurementModule.cpp MeasurementModule.h ProfileCommand.cpp CprCommand.cpp
          MarkupsCommand.cpp MarkupsItems.cpp MarkupsItems.h measurement.json
  LIBS viren_measurement_logic viren_core viren_ui Qt5::Gui)
