# viren_plugin_measurement: `viren-cli profile` (cross-sections and stenoses along a path) and
# `viren-cli cpr` (curved planar reformation).
viren_add_plugin(NAME measurement
  SOURCES MeasurementModule.cpp MeasurementModule.h ProfileCommand.cpp CprCommand.cpp
          measurement.json
  LIBS viren_measurement_logic viren_core Qt5::Gui)
