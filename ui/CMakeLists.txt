# viren_ui: shared widgets (slice view, window/level presets, layout manager) and the UI-side
# registries (panes, actions) that plugins with panes fill.
add_library(viren_ui SHARED
  src/SliceViewerModel.cpp include/viren/ui/SliceViewerModel.h
  src/SliceRenderer.cpp include/viren/ui/SliceRenderer.h
  src/PatientOverlay.cpp include/viren/ui/PatientOverlay.h
  src/SliceView.cpp include/viren/ui/SliceView.h
  src/WindowLevel.cpp include/viren/ui/WindowLevel.h
  src/LayoutManager.cpp include/viren/ui/LayoutManager.h
  src/StudyPane.cpp include/viren/ui/StudyPane.h
  src/SaveGuard.cpp include/viren/ui/SaveGuard.h
  src/KeyBindings.cpp include/viren/ui/KeyBindings.h
  include/viren/ui/UiModuleInterface.h
  include/viren/ui/JobProgressBar.h
)
target_include_directories(viren_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(viren_ui PUBLIC viren_core Qt5::Widgets)
install(TARGETS viren_ui LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
