find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
include(GoogleTest)

set(VIREN_TEST_DEFS VIREN_SOURCE_DIR="${PROJECT_SOURCE_DIR}" VIREN_BINARY_DIR="${PROJECT_BINARY_DIR}")

# The GoogleTest main of every test executable without a QApplication: VTK errors and warnings
# fail the test that caused them (common/VtkMessageCheck.h).
add_library(viren_test_main STATIC common/unit_main.cpp)
target_link_libraries(viren_test_main PUBLIC GTest::gtest VTK::CommonCore)

# Logic unit tests, no display. One executable per area; files are picked up by glob. An area
# without tests is a configure error, never a silently missing executable.
function(viren_unit_tests name dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT srcs)
    message(FATAL_ERROR "${name}: no tests in tests/${dir}")
  endif()
  add_executable(${name} ${srcs})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/common)
  target_compile_definitions(${name} PRIVATE ${VIREN_TEST_DEFS})
  target_link_libraries(${name} PRIVATE viren_test_main ${ARGN})
  # Each test's CTest TIMEOUT: ${name}_TIMEOUT where set before the call, else CTest's 1500 s.
  set(timeout 1500)
  if(DEFINED ${name}_TIMEOUT)
    set(timeout ${${name}_TIMEOUT})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit TIMEOUT ${timeout})
endfunction()

add_subdirectory(fakeplugins)
viren_unit_tests(viren_core_tests unit/core viren_core Qt5::Test)
add_dependencies(viren_core_tests viren_fake_plugins)
target_compile_definitions(viren_core_tests PRIVATE
  VIREN_FAKE_PLUGIN_DIR="${CMAKE_BINARY_DIR}/tests/fakeplugins/out")
# The session file (core's Session.h) with the io module's NRRD reader and writer registered.
# GDCM: a DICOM series referenced by its Series Instance UID (tests/common/DicomSeriesWriter.h).
viren_unit_tests(viren_session_tests unit/session viren_io_logic viren_core Qt5::Core ZLIB::ZLIB
  gdcmMSFF gdcmDSED gdcmCommon)
viren_unit_tests(viren_io_tests unit/io viren_io_logic viren_core gdcmMSFF gdcmDSED gdcmCommon
  ZLIB::ZLIB VTK::IOXML)

viren_unit_tests(viren_enhancement_tests unit/enhancement viren_enhancement_logic viren_io_logic
  viren_core)
add_dependencies(viren_enhancement_tests viren-cli)
viren_unit_tests(viren_segmentation_tests unit/segmentation viren_segmentation_logic
  viren_io_logic viren_core)
add_dependencies(viren_segmentation_tests viren-cli)
viren_unit_tests(viren_pathfinding_tests unit/pathfinding viren_pathfinding_logic
  viren_segmentation_logic viren_io_logic viren_core)
viren_unit_tests(viren_surface_tests unit/surface viren_surface_logic viren_core)
viren_unit_tests(viren_measurement_tests unit/measurement viren_measurement_logic viren_io_logic viren_core)
# The unfolded views (cylindrical and cube) against analytic tubes and cavities and the colon
# phantom.
set(viren_unfold_tests_TIMEOUT 120)
viren_unit_tests(viren_unfold_tests unit/unfold viren_coverage_logic viren_io_logic viren_core)

# The coverage logic (issue 16): tube phantoms through the surface module's mesh.
viren_unit_tests(viren_coverage_tests unit/coverage viren_coverage_logic viren_surface_logic
  viren_navigation_logic viren_core Qt5::Core)
# The live coverage's presenter (issue 16) without a display: the coverage logic's tube phantom.
if(TARGET viren_coverage_presenter)
  set(viren_coverage_plugin_tests_TIMEOUT 300)
  viren_unit_tests(viren_coverage_plugin_tests unit/coverage_plugin viren_coverage_presenter
    viren_surface_logic viren_navigation_logic viren_core)
endif()
# The input plugin's service (issue 17) without a display: a fake HID backend drives a
# NavigationPosition.
if(TARGET viren_input_service)
  set(viren_input_plugin_tests_TIMEOUT 120)
  viren_unit_tests(viren_input_plugin_tests unit/input_plugin viren_input_service viren_core
    Qt5::Core)
endif()
# The Centerline and Segmentation panes' presenters and the item loaders their plugins register,
# without a display or a main window (fake view models).
viren_unit_tests(viren_pathfinding_plugin_tests unit/pathfinding_plugin viren_pathfinding_ui
  viren_core)
viren_unit_tests(viren_segmentation_plugin_tests unit/segmentation_plugin viren_segmentation_ui
  viren_core)
# The analysis panes' presenter (lumen profile, cross-section, CPR) without a display.
viren_unit_tests(viren_measurement_plugin_tests unit/measurement_plugin
  viren_measurement_presenter viren_core)
# The unfolded views' presenter (the Unfolded and Unfolded cube panes' state) without a display.
viren_unit_tests(viren_unfold_plugin_tests unit/unfold_plugin viren_coverage_presenter viren_core)
# The Measurements presenter (placing, dragging, the table's rows) without a display.
viren_unit_tests(viren_measurement_tools_tests unit/measurement_tools
  viren_measurement_tools_presenter viren_core)
# The Findings presenter (marking, the pane's rows, edits) without a display.
viren_unit_tests(viren_report_plugin_tests unit/report_plugin viren_report_findings_presenter
  viren_core)
# The report logic (content, HTML, PDF, DICOM read back with GDCM) headless; the rendered key
# images and the overview under a display (tests skip without one).
viren_unit_tests(viren_report_tests unit/report viren_report_logic viren_core Qt5::Gui
  gdcmMSFF gdcmDSED gdcmCommon)
# The DICOM browser's presenter (the tree from a study database of synthetic DICOM, filters,
# query trees, the drop rule, thumbnails) and the PACS nodes' validation and settings.
viren_unit_tests(viren_dicomnet_plugin_tests unit/dicomnet_plugin viren_dicomnet_presenter
  viren_core Qt5::Gui gdcmMSFF gdcmDSED gdcmCommon)
viren_unit_tests(viren_navigation_tests unit/navigation viren_navigation_logic viren_navigation_presenter
  viren_segmentation_logic viren_core)
# The input logic (issue 17): the device table and decoder, the fake HID backend and the
# DeviceManager's threads, the axis processing and profiles, the whole chain to the camera on
# synthetic tubes, and the property test of random device input in the lumen.
set(viren_input_tests_TIMEOUT 120)
viren_unit_tests(viren_input_tests unit/input viren_input_logic viren_navigation_logic viren_core)
# `viren-cli input-devices` and `hid-decode` (issue 17): the built viren-cli with the input
# plugin; the devices through the fake backend (VIREN_HID_REPLAY).
viren_unit_tests(viren_input_cli_tests unit/input_cli Qt5::Core)
add_dependencies(viren_input_cli_tests viren-cli viren_plugin_input)
# The CLI contracts run the built viren-cli; the surface test re-reads meshes (readSurface) and
# takes the colon phantom's centre curve (colonCentreCurve).
# GDCM: the info test writes a DICOM series with tests/common/DicomSeriesWriter.h.
viren_unit_tests(viren_cli_tests unit/cli Qt5::Core Qt5::Gui viren_surface_logic viren_io_logic
  ZLIB::ZLIB gdcmMSFF gdcmDSED gdcmCommon)
add_dependencies(viren_cli_tests viren-cli)

# A real DICOM server for the network tests (Debian's Orthanc as a child process on free ports,
# filled through its REST API) and the synthetic DICOM data they send it.
add_library(viren_orthanc_fixture STATIC common/OrthancServer.cpp)
target_include_directories(viren_orthanc_fixture PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_compile_definitions(viren_orthanc_fixture PRIVATE ${VIREN_TEST_DEFS})
target_link_libraries(viren_orthanc_fixture PUBLIC Qt5::Core Qt5::Network DCMTK::dcmdata
  DCMTK::ofstd PRIVATE gdcmMSFF gdcmDSED gdcmCommon)

# The local study database and DICOM networking (modules/dicomnet/logic; the network against the
# Orthanc fixture, skipped without Orthanc); GDCM writes the synthetic instances
# (tests/common/DicomSeriesWriter.h). The `viren-cli db` and `pacs` tests run the built viren-cli
# with the dicomnet plugin. A hang guard: every test ends within 180 s.
set(viren_dicomnet_tests_TIMEOUT 180)
viren_unit_tests(viren_dicomnet_tests unit/dicomnet viren_dicomnet_logic viren_core Qt5::Core
  Qt5::Sql gdcmMSFF gdcmDSED gdcmCommon)
target_link_libraries(viren_dicomnet_tests PRIVATE viren_orthanc_fixture)
add_dependencies(viren_dicomnet_tests viren-cli viren_plugin_dicomnet)
# Retrieve time of a 134-slice series by C-GET and C-MOVE from a local Orthanc, DCMTK's getscu
# and movescu timed beside (tools/bench_pacs_retrieve.cpp; reported, never asserted).
add_executable(viren_bench_pacs_retrieve ${PROJECT_SOURCE_DIR}/tools/bench_pacs_retrieve.cpp)
target_compile_definitions(viren_bench_pacs_retrieve PRIVATE ${VIREN_TEST_DEFS})
target_link_libraries(viren_bench_pacs_retrieve PRIVATE viren_orthanc_fixture viren_dicomnet_logic
  viren_core)

# Benchmarks (reported, never asserted as timings).
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
add_executable(viren_benchmarks ${bench_srcs})
target_include_directories(viren_benchmarks PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_compile_definitions(viren_benchmarks PRIVATE ${VIREN_TEST_DEFS})
target_link_libraries(viren_benchmarks PRIVATE benchmark::benchmark viren_io_logic viren_core
  viren_enhancement_logic viren_segmentation_logic viren_pathfinding_logic viren_rendering_logic
  viren_navigation_logic viren_measurement_logic viren_coverage_logic viren_surface_logic ZLIB::ZLIB
  gdcmMSFF gdcmDSED gdcmCommon)
# The latency from a 6-DOF device's report to the camera's move (bench_input.cpp).
target_link_libraries(viren_benchmarks PRIVATE viren_input_logic)
# The endoscopic frame rate with the live coverage on and off (bench_coverage_live.cpp).
target_link_libraries(viren_benchmarks PRIVATE viren_coverage_presenter)

# A short smoke run of the benchmarks on the real JPEG-2000 series (skips itself when the data is
# absent): proves the benchmark binary works; its figures are printed, never asserted.
add_test(NAME bench.smoke COMMAND viren_benchmarks --benchmark_filter=Jpeg2000Real/0
         --benchmark_min_time=0.01)
set_tests_properties(bench.smoke PROPERTIES LABELS bench TIMEOUT 300)

# The fuzzers' corpora as regression tests: each fuzz target's LLVMFuzzerTestOneInput with a
# replay main (fuzz/replay_main.cpp, no libFuzzer, so gcc builds it in every build) runs every
# corpus file, one test per file; under the asan preset with the sanitizers.
file(GLOB fuzz_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_*.cpp)
foreach(src ${fuzz_srcs})
  get_filename_component(fname ${src} NAME_WE)
  string(REGEX REPLACE "^fuzz_" "" format ${fname})
  file(GLOB corpus CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${format}/*)
  if(NOT corpus)
    message(FATAL_ERROR "${fname}: no corpus in tests/fuzz/corpus/${format}")
  endif()
  add_executable(${fname}_replay ${src} fuzz/replay_main.cpp)
  target_link_libraries(${fname}_replay PRIVATE viren_io_logic viren_core)
  foreach(input ${corpus})
    get_filename_component(iname ${input} NAME)
    add_test(NAME fuzz.replay.${format}.${iname} COMMAND ${fname}_replay ${input})
    set_tests_properties(fuzz.replay.${format}.${iname} PROPERTIES LABELS fuzz TIMEOUT 60)
  endforeach()
  # libFuzzer targets: one per reader we parse ourselves (configure with clang and
  # -DVIREN_BUILD_FUZZERS=ON).
  if(VIREN_BUILD_FUZZERS)
    add_executable(${fname} ${src})
    target_compile_options(${fname} PRIVATE -fsanitize=fuzzer)
    target_link_options(${fname} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${fname} PRIVATE viren_io_logic viren_core)
  endif()
endforeach()

add_subdirectory(gui)

# The cohort workflow (packaging/workflows/cohort, Snakemake) on three synthetic colon studies:
# `run` (every output, the summary's three rows, a rerun with nothing to do, a failed and a
# missing study in the summary) and `resume` (a run killed midway, resumed). Skipped (77)
# without snakemake.
foreach(mode run resume)
  add_test(NAME workflow.cohort.${mode}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/workflow/cohort_workflow_test.sh
      $<TARGET_FILE:viren-cli> ${PROJECT_SOURCE_DIR}/packaging/workflows/cohort ${mode})
  set_tests_properties(workflow.cohort.${mode} PROPERTIES LABELS workflow TIMEOUT 180
    SKIP_RETURN_CODE 77 ENVIRONMENT "VIREN_PLUGIN_PATH=${VIREN_PLUGIN_OUTPUT_DIR}")
endforeach()
# Its PACS source against Debian's Orthanc (free ports, temporary configuration): two studies
# stored, queried, retrieved and prepared. Skipped (77) without snakemake, Orthanc or `pacs`.
add_test(NAME workflow.cohort.pacs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/workflow/cohort_pacs_test.sh $<TARGET_FILE:viren-cli>
    ${PROJECT_SOURCE_DIR}/packaging/workflows/cohort)
set_tests_properties(workflow.cohort.pacs PROPERTIES LABELS workflow TIMEOUT 180
  SKIP_RETURN_CODE 77 ENVIRONMENT "VIREN_PLUGIN_PATH=${VIREN_PLUGIN_OUTPUT_DIR}")
