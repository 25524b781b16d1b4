# The ITK peer for tools/compare_itk_io.py: ITK's readers and writers and its connected threshold,
# run as one process per measurement, side by side with viren-cli. A benchmark peer only, never a
# product dependency (packaging/install-bench-deps.sh installs Debian's libinsighttoolkit5-dev).
#   cmake -S tools/itk_peer -B build-itk-peer -G Ninja && cmake --build build-itk-peer
cmake_minimum_required(VERSION 3.16)
project(viren_itk_peer C CXX)
set(CMAKE_CXX_STANDARD 17)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_package(ITK REQUIRED COMPONENTS ITKIOImageBase ITKIONRRD ITKIONIFTI ITKIOMeta
             ITKRegionGrowing ITKImageStatistics)
include(${ITK_USE_FILE})
add_executable(itk_peer itk_peer.cpp)
target_link_libraries(itk_peer PRIVATE ${ITK_LIBRARIES})
