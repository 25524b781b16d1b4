# viren_io_logic: readers and writers (own header parsers for NRRD, NIfTI, MetaImage; GDCM for
# DICOM; VTK XML for .vti; nifticlib for the NIfTI qform quaternion). No QtWidgets.
find_path(NIFTI_INCLUDE_DIR nifti2_io.h PATH_SUFFIXES nifti REQUIRED)
find_library(NIFTI2_LIBRARY nifti2 REQUIRED)
file(GLOB IO_LOGIC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(viren_io_logic SHARED ${IO_LOGIC_SOURCES})
target_include_directories(viren_io_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(viren_io_logic SYSTEM PRIVATE ${NIFTI_INCLUDE_DIR})
target_link_libraries(viren_io_logic
  PUBLIC viren_core
  PRIVATE ZLIB::ZLIB libdeflate::libdeflate Threads::Threads VTK::IOXML VTK::IOImage gdcmMSFF gdcmDSED gdcmCommon gdcmIOD
  ${NIFTI2_LIBRARY})
install(TARGETS viren_io_logic LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
