# Rendering and GUI tests (run under Xvfb by packaging/run-tests.sh; Qt's offscreen platform
# works too). Screenshots are compared with tests/baselines within a tolerance.
add_executable(viren_gui_tests gui_main.cpp test_slice_view.cpp test_main_window.cpp
  test_enhancement.cpp test_segmentation.cpp test_progress_cancel.cpp test_save_guard.cpp
  test_study_lifecycle.cpp test_pathfinding.cpp test_surface.cpp test_endoscopic.cpp
  test_measurement_items.cpp test_tools_shortcuts.cpp)
target_include_directories(viren_gui_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
target_compile_definitions(viren_gui_tests PRIVATE ${VIREN_TEST_DEFS})
# GDCM: test_progress_cancel writes a DICOM series; surface logic: test_surface reads the mesh.
target_link_libraries(viren_gui_tests PRIVATE viren_workstation viren_io_logic viren_surface_logic
  GTest::gtest Qt5::Test gdcmMSFF gdcmDSED gdcmCommon)
get_property(plugins GLOBAL PROPERTY VIREN_PLUGINS)
add_dependencies(viren_gui_tests ${plugins})
# The Lumen profile, Cross-section and CPR panes on a tube with a narrowing.
target_sources(viren_gui_tests PRIVATE test_measurement.cpp)
# The Unfolded and Unfolded cube panes on the colon phantom with its centre curve as the path.
target_sources(viren_gui_tests PRIVATE test_unfold.cpp)
target_link_libraries(viren_gui_tests PRIVATE viren_navigation_logic)
# File > Export report... (the report plugin's exporter) on a tube with two findings.
target_sources(viren_gui_tests PRIVATE test_report_export.cpp)
gtest_discover_tests(viren_gui_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gui
  ENVIRONMENT "VIREN_PLUGIN_PATH=${VIREN_PLUGIN_OUTPUT_DIR}")

# Sessions in the workstation: save and open, the unsaved-changes questions, read-only and full
# targets, autosave and recovery; and crash recovery end to end (SIGKILL, then --recover).
add_executable(viren_session_gui_tests gui_main.cpp test_session.cpp)
target_include_directories(viren_session_gui_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
target_compile_definitions(viren_session_gui_tests PRIVATE ${VIREN_TEST_DEFS})
target_link_libraries(viren_session_gui_tests PRIVATE viren_workstation viren_io_logic GTest::gtest
  Qt5::Test)
add_dependencies(viren_session_gui_tests ${plugins})
gtest_discover_tests(viren_session_gui_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gui
  ENVIRONMENT "VIREN_PLUGIN_PATH=${VIREN_PLUGIN_OUTPUT_DIR}")
add_test(NAME gui.session.crash_recovery
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/session_recovery_test.sh $<TARGET_FILE:viren-cli>
    $<TARGET_FILE:viren> ${CMAKE_CURRENT_BINARY_DIR}/session_recovery)
set_tests_properties(gui.session.crash_recovery PROPERTIES LABELS gui TIMEOUT 180)

# The Overview pane on its own (the rendering panes' library, no main window).
add_executable(viren_overview_tests gui_main.cpp test_overview.cpp)
target_include_directories(viren_overview_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
target_compile_definitions(viren_overview_tests PRIVATE ${VIREN_TEST_DEFS})
target_link_libraries(viren_overview_tests PRIVATE viren_rendering_ui viren_workstation
  GTest::gtest Qt5::Test)
vtk_module_autoinit(TARGETS viren_overview_tests
  MODULES VTK::FiltersCore VTK::InteractionStyle VTK::RenderingCore VTK::RenderingFreeType
          VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::GUISupportQt)
gtest_discover_tests(viren_overview_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gui)

# The panes' parts on their own, without the main window and its plugins: the Centerline 3D
# view's VTK pipeline (PathScene3D) rendered offscreen, and the panes' spin boxes against the
# parameter tables the CLI checks.
if(TARGET viren_pathfinding_ui AND TARGET viren_segmentation_ui)
  add_executable(viren_pane_tests gui_main.cpp test_path_scene.cpp test_pane_parameters.cpp)
  target_include_directories(viren_pane_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
  target_compile_definitions(viren_pane_tests PRIVATE ${VIREN_TEST_DEFS})
  target_link_libraries(viren_pane_tests PRIVATE viren_pathfinding_ui viren_segmentation_ui
    viren_workstation GTest::gtest Qt5::Test)
  vtk_module_autoinit(TARGETS viren_pane_tests
    MODULES VTK::FiltersCore VTK::InteractionStyle VTK::RenderingCore VTK::RenderingOpenGL2
            VTK::GUISupportQt)
  gtest_discover_tests(viren_pane_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gui)
endif()

# The program's own --screenshot path, end to end: phantom -> viren --screenshot -> baseline.
add_executable(viren_image_compare image_compare_main.cpp)
target_include_directories(viren_image_compare PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
target_compile_definitions(viren_image_compare PRIVATE ${VIREN_TEST_DEFS})
target_link_libraries(viren_image_compare PRIVATE Qt5::Gui)
add_test(NAME gui.screenshot.head_phantom
  COMMAND ${CMAKE_COMMAND}
    -DCLI=$<TARGET_FILE:viren-cli> -DVIREN=$<TARGET_FILE:viren>
    -DCOMPARE=$<TARGET_FILE:viren_image_compare> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/screenshot
    -P ${CMAKE_CURRENT_SOURCE_DIR}/screenshot_test.cmake)
set_tests_properties(gui.screenshot.head_phantom PROPERTIES LABELS gui TIMEOUT 120)
add_test(NAME gui.workstation.bad_arguments
  COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:viren-cli> -DVIREN=$<TARGET_FILE:viren>
    -DWORK=${CMAKE_CURRENT_BINARY_DIR}/workstation_args -P ${CMAKE_CURRENT_SOURCE_DIR}/workstation_args_test.cmake)
set_tests_properties(gui.workstation.bad_arguments PROPERTIES LABELS gui TIMEOUT 120)

# The endoscopic view rendered offscreen (VTK GPU ray casting on the display's OpenGL).
add_executable(viren_render_tests test_endoscopic_render.cpp)
target_include_directories(viren_render_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
target_compile_definitions(viren_render_tests PRIVATE ${VIREN_TEST_DEFS})
target_link_libraries(viren_render_tests PRIVATE viren_test_main viren_rendering_logic
  viren_io_logic Qt5::Gui opencv_core opencv_videoio VTK::RenderingCore)
gtest_discover_tests(viren_render_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gui)

# Every layout preset fits 1366 x 768 and 1920 x 1080, with a window manager (openbox) and
# without: each run gets its own virtual screen of that size.
add_executable(viren_layout_fit_tests gui_main.cpp test_layout_fit.cpp)
target_include_directories(viren_layout_fit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
target_compile_definitions(viren_layout_fit_tests PRIVATE ${VIREN_TEST_DEFS})
target_link_libraries(viren_layout_fit_tests PRIVATE viren_workstation viren_io_logic GTest::gtest
  Qt5::Test)
add_dependencies(viren_layout_fit_tests ${plugins})
foreach(screen 1366x768 1920x1080)
  foreach(wm none openbox)
    add_test(NAME gui.layout_fit.${screen}.${wm}
      COMMAND xvfb-run -a -s "-screen 0 ${screen}x24 -noreset"
        sh ${CMAKE_CURRENT_SOURCE_DIR}/with_window_manager.sh ${wm}
        $<TARGET_FILE:viren_layout_fit_tests>)
    set_tests_properties(gui.layout_fit.${screen}.${wm} PROPERTIES LABELS gui TIMEOUT 180
      ENVIRONMENT "VIREN_PLUGIN_PATH=${VIREN_PLUGIN_OUTPUT_DIR}")
  endforeach()
endforeach()

# The measurement tools and the Measurements pane through the main window (issue 13).
add_executable(viren_measurement_gui_tests gui_main.cpp test_measurement_tools.cpp)
target_include_directories(viren_measurement_gui_tests PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/../common)
target_compile_definitions(viren_measurement_gui_tests PRIVATE ${VIREN_TEST_DEFS})
target_link_libraries(viren_measurement_gui_tests PRIVATE viren_workstation viren_io_logic
  GTest::gtest Qt5::Test)
add_dependencies(viren_measurement_gui_tests ${plugins})
gtest_discover_tests(viren_measurement_gui_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gui
  ENVIRONMENT "VIREN_PLUGIN_PATH=${VIREN_PLUGIN_OUTPUT_DIR}")

# File > Export fly-through video... through the main window (issue 14).
add_executable(viren_video_gui_tests gui_main.cpp test_video_export.cpp)
target_include_directories(viren_video_gui_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
target_compile_definitions(viren_video_gui_tests PRIVATE ${VIREN_TEST_DEFS})
target_link_libraries(viren_video_gui_tests PRIVATE viren_workstation viren_io_logic
  viren_rendering_logic GTest::gtest Qt5::Test opencv_core opencv_videoio)
add_dependencies(viren_video_gui_tests ${plugins})
gtest_discover_tests(viren_video_gui_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gui
  ENVIRONMENT "VIREN_PLUGIN_PATH=${VIREN_PLUGIN_OUTPUT_DIR}")
# Findings through the main window (issue 14): marking, the Findings pane, key images.
add_executable(viren_findings_gui_tests gui_main.cpp test_findings.cpp)
target_include_directories(viren_findings_gui_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
target_compile_definitions(viren_findings_gui_tests PRIVATE ${VIREN_TEST_DEFS})
target_link_libraries(viren_findings_gui_tests PRIVATE viren_workstation viren_io_logic
  GTest::gtest Qt5::Test)
add_dependencies(viren_findings_gui_tests ${plugins})
gtest_discover_tests(viren_findings_gui_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gui
  ENVIRONMENT "VIREN_PLUGIN_PATH=${VIREN_PLUGIN_OUTPUT_DIR}")
# The DICOM browser through the main window (issue 15): drop import, the pane's tree, search and
# opening, the PACS nodes dialog; against a real Orthanc (skipped when absent) the query, the
# retrieve and the pane's screenshot after a query.
add_executable(viren_dicomnet_gui_tests gui_main.cpp test_dicom_browser.cpp
  test_dicom_browser_pacs.cpp)
target_include_directories(viren_dicomnet_gui_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
target_compile_definitions(viren_dicomnet_gui_tests PRIVATE ${VIREN_TEST_DEFS})
target_link_libraries(viren_dicomnet_gui_tests PRIVATE viren_workstation viren_io_logic
  viren_orthanc_fixture GTest::gtest Qt5::Test gdcmMSFF gdcmDSED gdcmCommon)
add_dependencies(viren_dicomnet_gui_tests ${plugins})
gtest_discover_tests(viren_dicomnet_gui_tests DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS gui TIMEOUT 180
  ENVIRONMENT "VIREN_PLUGIN_PATH=${VIREN_PLUGIN_OUTPUT_DIR}")

# The live coverage through the main window (issue 16): the Coverage pane after a short flight
# and the overview coloured seen / unseen against a baseline.
add_executable(viren_coverage_gui_tests gui_main.cpp test_coverage.cpp)
target_include_directories(viren_coverage_gui_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
target_compile_definitions(viren_coverage_gui_tests PRIVATE ${VIREN_TEST_DEFS})
target_link_libraries(viren_coverage_gui_tests PRIVATE viren_workstation viren_io_logic
  GTest::gtest Qt5::Test)
add_dependencies(viren_coverage_gui_tests ${plugins})
gtest_discover_tests(viren_coverage_gui_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gui
  TIMEOUT 300 ENVIRONMENT "VIREN_PLUGIN_PATH=${VIREN_PLUGIN_OUTPUT_DIR}")

# The input devices through the main window (issue 17): a replayed SpaceMouse flies the
# endoscopic camera and vanishes; the Input settings dialog (live bars, key conflicts, profiles)
# and its Devices page against a baseline.
add_executable(viren_input_gui_tests gui_main.cpp test_input.cpp)
target_include_directories(viren_input_gui_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
target_compile_definitions(viren_input_gui_tests PRIVATE ${VIREN_TEST_DEFS})
target_link_libraries(viren_input_gui_tests PRIVATE viren_workstation viren_io_logic
  viren_input_logic GTest::gtest Qt5::Test)
add_dependencies(viren_input_gui_tests ${plugins})
gtest_discover_tests(viren_input_gui_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gui
  TIMEOUT 180 ENVIRONMENT "VIREN_PLUGIN_PATH=${VIREN_PLUGIN_OUTPUT_DIR}")

# Key bindings and the full-screen endoscopic view (issue 17): menu actions, slice navigation
# and flight keys rebound through KeyBindings, Help showing the keys; F11 full screen with the
# HUD and stereo, back into the pane.
add_executable(viren_keys_gui_tests gui_main.cpp test_key_bindings.cpp test_endoscopic_fullscreen.cpp)
target_include_directories(viren_keys_gui_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
target_compile_definitions(viren_keys_gui_tests PRIVATE ${VIREN_TEST_DEFS})
target_link_libraries(viren_keys_gui_tests PRIVATE viren_workstation viren_io_logic GTest::gtest
  Qt5::Test)
add_dependencies(viren_keys_gui_tests ${plugins})
gtest_discover_tests(viren_keys_gui_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gui TIMEOUT 240
  ENVIRONMENT "VIREN_PLUGIN_PATH=${VIREN_PLUGIN_OUTPUT_DIR}")
