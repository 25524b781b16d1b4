# viren_segmentation_logic: region growing, thresholds, morphology, label maps. No QtWidgets.
file(GLOB SEG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(viren_segmentation_logic SHARED ${SEG_SOURCES})
target_include_directories(viren_segmentation_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# viren_io_logic: NRRD (seg.nrrd key/values) and NIfTI label map files.
target_link_libraries(viren_segmentation_logic PUBLIC viren_core viren_grid PRIVATE viren_io_logic)
install(TARGETS viren_segmentation_logic LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# The threshold pass of the region grower is a simple loop over each row, but GCC's -O2 cost
# model ("very cheap") does not vectorize loops whose trip count is unknown: allow it there
# (measured: the pass over 512 x 512 x 400 int16 goes from about 100 ms to 30 ms).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(RegionGrower.cpp PROPERTIES COMPILE_OPTIONS -fvect-cost-model=dynamic)
endif()
