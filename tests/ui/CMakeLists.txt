# GUI tests (QtTest). The document and scene-builder tests need no display; the widget
# and rendering tests run under Xvfb (Mesa llvmpipe), as the README's headless runs do.
if(NOT TARGET fieldcal_ui)
  return()  # FIELDCAL_BUILD_GUI=OFF (the core-only preset): nothing to test here
endif()
find_package(Qt5 5.12 REQUIRED COMPONENTS Test Widgets)
find_package(VTK 9.1 REQUIRED COMPONENTS ${FIELDCAL_VTK_COMPONENTS})
find_program(XVFB_RUN xvfb-run)

set(FIELDCAL_UI_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(FIELDCAL_UI_BASELINES ${CMAKE_CURRENT_SOURCE_DIR}/baselines)

function(fieldcal_ui_test name)
  cmake_parse_arguments(T "DISPLAY" "" "" ${ARGN})
  add_executable(${name} ${name}.cpp test_support.h)
  set_target_properties(${name} PROPERTIES AUTOMOC ON)
  target_link_libraries(${name} PRIVATE fieldcal_ui Qt5::Test)
  target_compile_definitions(${name} PRIVATE
    FIELDCAL_UI_TEST_DATA="${FIELDCAL_UI_TEST_DATA}"
    FIELDCAL_UI_BASELINES="${FIELDCAL_UI_BASELINES}"
    FIELDCAL_UI_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}"
    FIELDCAL_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/resources/samples"
    FIELDCAL_CLI_EXE="$<TARGET_FILE:fieldcal-cli>"
    FIELDCAL_GUI_EXE="$<TARGET_FILE:fieldcal>")
  add_dependencies(${name} fieldcal-cli fieldcal)
  fieldcal_warnings(${name})
  vtk_module_autoinit(TARGETS ${name} MODULES ${VTK_LIBRARIES})
  if(T_DISPLAY)
    if(NOT XVFB_RUN)
      message(STATUS "xvfb-run not found: ${name} is built but not registered with ctest")
      return()
    endif()
    add_test(NAME ui.${name}
      COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:${name}>)
    # Two `xvfb-run -a` starting at once can pick the same display number.
    set_tests_properties(ui.${name} PROPERTIES RESOURCE_LOCK xvfb)
  else()
    add_test(NAME ui.${name} COMMAND ${name})
  endif()
  # Keep the user's QSettings out of it; widgets without a display use offscreen.
  set_tests_properties(ui.${name} PROPERTIES
    ENVIRONMENT "XDG_CONFIG_HOME=${CMAKE_CURRENT_BINARY_DIR}/config;XDG_RUNTIME_DIR=${CMAKE_CURRENT_BINARY_DIR}/runtime"
    TIMEOUT 180 LABELS gui)
endfunction()

fieldcal_ui_test(test_scene_builders)
fieldcal_ui_test(test_document)
fieldcal_ui_test(test_document_spec)
fieldcal_ui_test(test_cli_identity)
fieldcal_ui_test(test_open_peer_tables)
fieldcal_ui_test(test_window_extras)
fieldcal_ui_test(test_widgets DISPLAY)
fieldcal_ui_test(test_model_controls DISPLAY)
fieldcal_ui_test(test_rendering DISPLAY)
fieldcal_ui_test(test_view_camera DISPLAY)
fieldcal_ui_test(test_node_table DISPLAY)
fieldcal_ui_test(test_wheel_focus DISPLAY)
# The same checks with Qt scaling the window by 2, as on a HiDPI screen.
if(TARGET test_view_camera AND XVFB_RUN)
  add_test(NAME ui.test_view_camera_hidpi
    COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:test_view_camera>)
  set_tests_properties(ui.test_view_camera_hidpi PROPERTIES RESOURCE_LOCK xvfb TIMEOUT 180 LABELS gui
    ENVIRONMENT "QT_SCALE_FACTOR=2;FIELDCAL_EXPECT_TEXT_SCALE=2;XDG_CONFIG_HOME=${CMAKE_CURRENT_BINARY_DIR}/config;XDG_RUNTIME_DIR=${CMAKE_CURRENT_BINARY_DIR}/runtime")
endif()
fieldcal_ui_test(test_session_truth DISPLAY)
fieldcal_ui_test(test_gui_export DISPLAY)
fieldcal_ui_test(test_parameter_slider DISPLAY)
fieldcal_ui_test(test_background_jobs DISPLAY)
fieldcal_ui_test(test_fit_progress)

# Smoke test of the real executable on the bundled sample site (the README's main job
# without a display): opens the sample, renders the whole window, writes the PNG, exits 0.
if(XVFB_RUN AND EXISTS ${PROJECT_SOURCE_DIR}/resources/samples/ac/snapshot.csv)
  add_test(NAME ui.app_sample_screenshot
    COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:fieldcal>
      --screenshot ${CMAKE_CURRENT_BINARY_DIR}/sample_screenshot.png)
  set_tests_properties(ui.app_sample_screenshot PROPERTIES RESOURCE_LOCK xvfb TIMEOUT 120 LABELS gui
    ENVIRONMENT "XDG_CONFIG_HOME=${CMAKE_CURRENT_BINARY_DIR}/config;XDG_RUNTIME_DIR=${CMAKE_CURRENT_BINARY_DIR}/runtime")
endif()
