# viren_plugin_pathfinding: `viren-cli centerline` / `skeleton`, the Centerline pane and its 3D
# view.
# The 3D view's VTK modules beyond what the top level finds.
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel CommonMath FiltersCore
             FiltersSources GUISupportQt InteractionStyle RenderingCore RenderingOpenGL2)
file(GLOB PLUGIN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
viren_add_plugin(NAME pathfinding
  SOURCES ${PLUGIN_SOURCES} pathfinding.json
  LIBS viren_pathfinding_logic viren_surface_logic viren_core viren_ui VTK::CommonCore VTK::CommonDataModel
       VTK::CommonMath VTK::FiltersCore VTK::FiltersSources VTK::GUISupportQt
       VTK::InteractionStyle VTK::RenderingCore VTK::RenderingOpenGL2)
# Object factories (OpenGL renderer, interactor styles) of the modules the plugin uses.
vtk_module_autoinit(TARGETS viren_plugin_pathfinding
  MODULES VTK::FiltersCore VTK::InteractionStyle VTK::RenderingCore VTK::RenderingOpenGL2
          VTK::GUISupportQt)
