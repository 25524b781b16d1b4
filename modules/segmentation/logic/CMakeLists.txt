# viren_segmentation_logic: region growing, thresholds, morphology, label maps. No QtWidgets.
file(GLOB SEG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT SEG_SOURCES)
  return()  # module not written yet
endif()
add_library(viren_segmentation_logic SHARED ${SEG_SOURCES})
target_include_directories(viren_segmentation_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(viren_segmentation_logic PUBLIC viren_core)
install(TARGETS viren_segmentation_logic LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
