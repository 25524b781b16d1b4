# viren-cli: the pipeline without a display (QtCore; QtGui's offscreen platform for the commands
# that lay out text).
add_executable(viren-cli cli/main.cpp cli/ProgressPrinter.cpp cli/ProgressPrinter.h)
target_link_libraries(viren-cli PRIVATE viren_core VTK::CommonCore Qt5::Gui)
install(TARGETS viren-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The workstation window as a library, so GUI tests drive the same code the program runs.
add_library(viren_workstation STATIC
  workstation/MainWindow.cpp workstation/MainWindow.h workstation/MainWindowStudy.cpp
  workstation/MainWindowFile.cpp workstation/MainWindowSession.cpp
  workstation/SessionState.cpp workstation/SessionState.h workstation/Autosave.cpp workstation/Autosave.h
  workstation/Launcher.cpp workstation/Launcher.h
  workstation/ModulesDialog.cpp workstation/ModulesDialog.h
  workstation/ModuleActions.cpp workstation/ModuleActions.h
  workstation/ToolBar.cpp workstation/ToolBar.h workstation/Shortcuts.cpp workstation/Shortcuts.h
  workstation/ShortcutsDialog.cpp workstation/ShortcutsDialog.h workstation/KeyImages.cpp
  ${PROJECT_SOURCE_DIR}/resources/viren.qrc)
target_include_directories(viren_workstation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/workstation)
target_link_libraries(viren_workstation PUBLIC viren_ui viren_core Qt5::Widgets)

# viren: the workstation program. QVTKOpenGLNativeWidget provides the OpenGL surface format
# the 3D panes need.
add_executable(viren workstation/main.cpp)
target_link_libraries(viren PRIVATE viren_workstation VTK::GUISupportQt VTK::RenderingOpenGL2)
install(TARGETS viren RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Both programs find the plugins next to them; make sure they are built with them.
get_property(plugins GLOBAL PROPERTY VIREN_PLUGINS)
if(plugins)
  add_dependencies(viren-cli ${plugins})
  add_dependencies(viren ${plugins})
endif()
