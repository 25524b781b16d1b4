# viren_core: data model, world geometry, plugin API, registries, progress, undo.
# Links VTK data types and QtCore only: never QtWidgets.
add_library(viren_core SHARED
  src/ImageGeometry.cpp
  src/Volume.cpp
  src/LargeBuffer.cpp
  src/Progress.cpp
  src/Study.cpp
  src/UndoStack.cpp
  src/VolumeIO.cpp
  src/AtomicFile.cpp
  src/PluginManager.cpp
  src/BackgroundJob.cpp
  src/CliArgs.cpp
  src/LabelMap.cpp
  src/PathItem.cpp
  src/LumenPreset.cpp include/viren/core/LumenPreset.h
  src/AnalysedPath.cpp include/viren/core/AnalysedPath.h
  src/DerivedItems.cpp
  src/MaskChoices.cpp
  src/Measurement.cpp
  src/Finding.cpp
  src/Session.cpp
  src/SessionRead.cpp
  src/SessionJson.cpp
  src/SessionArchive.cpp
  include/viren/core/Study.h
  include/viren/core/UndoStack.h
  include/viren/core/PluginManager.h
  include/viren/core/BackgroundJob.h
  src/NavigationPosition.cpp include/viren/core/NavigationPosition.h
)
target_include_directories(viren_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(viren_core PUBLIC Qt5::Core VTK::CommonCore VTK::CommonDataModel
  PRIVATE Threads::Threads ZLIB::ZLIB)
install(TARGETS viren_core LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
