viren_add_plugin(NAME io
  SOURCES IoModule.cpp IoModule.h InfoCommand.cpp ConvertCommand.cpp PhantomCommand.cpp IoCommands.h io.json
  LIBS viren_io_logic viren_core)
