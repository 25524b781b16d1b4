# viren_surface_logic: the organ's surface from a mask (flying edges, resolution reduction,
# windowed-sinc smoothing, decimation), its area and volume, export STL / OBJ / PLY / VTP.
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel CommonTransforms FiltersCore
             FiltersGeneral ImagingCore IOGeometry IOPLY IOXML)
file(GLOB SURFACE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(viren_surface_logic SHARED ${SURFACE_SOURCES})
target_include_directories(viren_surface_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(viren_surface_logic PUBLIC viren_core VTK::CommonCore VTK::CommonDataModel
  PRIVATE VTK::CommonTransforms VTK::FiltersCore VTK::FiltersGeneral VTK::ImagingCore
          VTK::IOGeometry VTK::IOPLY VTK::IOXML)
install(TARGETS viren_surface_logic LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
