# The pathfinding plugin in three parts, so that tests link what they test:
# - viren_pathfinding_presenter: the Centerline pane's presenter (PathPresenter) and the compound
#   command that publishes a result; QtCore/QtGui and the logic only, no QtWidgets, no slice
#   viewer (tested without a display through a fake PathViewModel);
# - viren_pathfinding_ui: the pane, the 3D view (its VTK pipeline in PathScene3D, rendered
#   offscreen by a test), the slice viewer's PathViewModel, the PATH.json item loader;
# - viren_plugin_pathfinding: the module entry point and `viren-cli centerline` / `skeleton`.
# The 3D view's VTK modules beyond what the top level finds.
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel CommonMath FiltersCore
             FiltersSources GUISupportQt InteractionStyle RenderingCore RenderingOpenGL2)

add_library(viren_pathfinding_presenter STATIC
  PathPresenter.cpp PathPresenter.h PathEnds.cpp PathViewModel.h PublishCenterlineCommand.cpp
  PublishCenterlineCommand.h)
set_target_properties(viren_pathfinding_presenter PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(viren_pathfinding_presenter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(viren_pathfinding_presenter PUBLIC viren_pathfinding_logic
  viren_surface_logic viren_core Qt5::Gui VTK::CommonCore VTK::CommonDataModel)

add_library(viren_pathfinding_ui STATIC
  PathPane.cpp PathPane.h PathScene3D.cpp PathScene3D.h PathView3D.cpp PathView3D.h
  SliceViewerPathModel.cpp SliceViewerPathModel.h PathLoader.cpp PathLoader.h)
set_target_properties(viren_pathfinding_ui PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(viren_pathfinding_ui PUBLIC viren_pathfinding_presenter viren_ui
  VTK::CommonCore VTK::CommonDataModel VTK::CommonMath VTK::FiltersCore VTK::FiltersSources
  VTK::GUISupportQt VTK::InteractionStyle VTK::RenderingCore VTK::RenderingOpenGL2)

viren_add_plugin(NAME pathfinding
  SOURCES PathfindingModule.cpp PathfindingModule.h CenterlineCommand.cpp pathfinding.json
  LIBS viren_pathfinding_ui)
# Object factories (OpenGL renderer, interactor styles) of the modules the plugin uses.
vtk_module_autoinit(TARGETS viren_plugin_pathfinding
  MODULES VTK::FiltersCore VTK::InteractionStyle VTK::RenderingCore VTK::RenderingOpenGL2
          VTK::GUISupportQt)
