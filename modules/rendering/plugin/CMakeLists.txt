# viren_plugin_rendering: `viren-cli render` / `flythrough`, and the Endoscopic view and Overview
# panes with their shared NavigationPresenter. The panes are a static library of their own
# (position-independent) so that the GUI tests can link them; the plugin is the module entry
# point and the commands. The presenter is a library apart that links QtCore and QtGui only (for
# QVector3D; no widgets, no viren_ui), so the linker keeps it testable without a display.
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel FiltersCore FiltersSources
             GUISupportQt InteractionStyle RenderingCore RenderingFreeType RenderingOpenGL2
             RenderingVolume RenderingVolumeOpenGL2)
set(rendering_vtk VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore VTK::FiltersSources
    VTK::GUISupportQt VTK::InteractionStyle VTK::RenderingCore VTK::RenderingFreeType
    VTK::RenderingOpenGL2 VTK::RenderingVolume VTK::RenderingVolumeOpenGL2)
add_library(viren_navigation_presenter STATIC NavigationPresenter.cpp NavigationPresenter.h)
set_target_properties(viren_navigation_presenter PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(viren_navigation_presenter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(viren_navigation_presenter PUBLIC viren_navigation_logic
  viren_pathfinding_logic viren_surface_logic viren_core Qt5::Core Qt5::Gui VTK::CommonCore
  VTK::CommonDataModel)
add_library(viren_rendering_ui STATIC
  UiNavigationHost.h OverviewScene.cpp OverviewScene.h EndoscopicView.cpp EndoscopicView.h
  EndoscopicPane.cpp EndoscopicPane.h OverviewView.cpp OverviewView.h
  OverviewPane.cpp OverviewPane.h WallMeasure.cpp WallMeasure.h EndoscopicViewMeasure.cpp
  FindingLink.cpp FindingLink.h InputLink.cpp InputLink.h EndoscopicViewKeys.cpp
  EndoscopicViewHud.cpp EndoscopicFullScreen.cpp)
set_target_properties(viren_rendering_ui PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(viren_rendering_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(viren_rendering_ui PUBLIC viren_navigation_presenter viren_rendering_logic viren_navigation_logic
  viren_surface_logic viren_core viren_ui ${rendering_vtk})
viren_add_plugin(NAME rendering
  SOURCES RenderingModule.cpp RenderingModule.h RenderCommand.cpp rendering.json
          VideoExporter.cpp VideoExporter.h VideoExportDialog.cpp VideoExportDialog.h
          NavigationSessionState.cpp NavigationSessionState.h
  LIBS viren_rendering_ui)
vtk_module_autoinit(TARGETS viren_plugin_rendering
  MODULES VTK::FiltersCore VTK::InteractionStyle VTK::RenderingCore VTK::RenderingFreeType
          VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::GUISupportQt)
