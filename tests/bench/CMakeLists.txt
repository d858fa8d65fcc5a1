# Developer benchmarks: nothing here is installed, and no test has a timing threshold
# (these print; the tests only check that they run and agree with the baseline).

find_program(BASH bash REQUIRED)

# The reference kernel is built for this machine on purpose (see its header).
set(FIELDCAL_BASELINE_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/baseline_direct_sum.cpp)

# fieldcal-bench: the fit and the corrector timed beside the -march=native -ffast-math
# direct sum (was `fieldcal-cli bench`). Parses its options as the CLI's subcommands do.
add_executable(fieldcal-bench fieldcal_bench.cpp ${FIELDCAL_BASELINE_SOURCE})
set_source_files_properties(${FIELDCAL_BASELINE_SOURCE}
  TARGET_DIRECTORY fieldcal-bench PROPERTIES COMPILE_OPTIONS "-O3;-march=native;-ffast-math")
target_link_libraries(fieldcal-bench PRIVATE fieldcal_cli_lib nlohmann_json::nlohmann_json)
fieldcal_warnings(fieldcal-bench)
# Runs end to end and prints the JSON keys the performance notes rely on.
add_test(NAME bench.fieldcal_bench_json
  COMMAND ${BASH} -c "$<TARGET_FILE:fieldcal-bench> --centers 64 --points 2000 --json | python3 -c 'import json,sys; d=json.load(sys.stdin); assert all(k in d for k in (\"centers\",\"points\",\"ns_per_point\",\"threads\",\"fit_ms\")) and d[\"baseline_max_rel_diff\"] < 1e-9, d'")

# Google Benchmark suites.
if(NOT FIELDCAL_BUILD_BENCHMARKS)
  return()
endif()
find_package(benchmark REQUIRED)

add_executable(fieldcal_bench_core bench_core.cpp ${FIELDCAL_BASELINE_SOURCE})
set_source_files_properties(${FIELDCAL_BASELINE_SOURCE}
  TARGET_DIRECTORY fieldcal_bench_core PROPERTIES COMPILE_OPTIONS "-O3;-march=native;-ffast-math")
target_include_directories(fieldcal_bench_core PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
target_link_libraries(fieldcal_bench_core PRIVATE fieldcal::internal benchmark::benchmark)
fieldcal_warnings(fieldcal_bench_core)
# Smoke run in the suite: the small sizes only, briefly.
add_test(NAME bench.core_smoke COMMAND fieldcal_bench_core --benchmark_filter=/144
         --benchmark_min_time=0.01)

if(FIELDCAL_BUILD_GUI AND TARGET fieldcal_ui_model)
  add_executable(fieldcal_bench_controller bench_controller.cpp)
  target_include_directories(fieldcal_bench_controller PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
  target_link_libraries(fieldcal_bench_controller PRIVATE fieldcal_ui_model benchmark::benchmark)
  fieldcal_warnings(fieldcal_bench_controller)
  add_test(NAME bench.controller_smoke COMMAND fieldcal_bench_controller --benchmark_filter=/144
           --benchmark_min_time=0.01)
  set_tests_properties(bench.controller_smoke PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
endif()

# The R^2 slider in the real main window, step -> repainted 3D view, by part (issue 13,
# item 5; docs/PERFORMANCE.md, "The interactive path"). Needs a display: Xvfb.
if(FIELDCAL_BUILD_GUI AND TARGET fieldcal_ui)
  find_package(VTK 9.1 REQUIRED COMPONENTS ${FIELDCAL_VTK_COMPONENTS})
  find_program(XVFB_RUN xvfb-run)
  add_executable(fieldcal_bench_slider bench_slider.cpp)
  target_link_libraries(fieldcal_bench_slider PRIVATE fieldcal_ui)
  fieldcal_warnings(fieldcal_bench_slider)
  vtk_module_autoinit(TARGETS fieldcal_bench_slider MODULES ${VTK_LIBRARIES})
  if(XVFB_RUN)
    # Smoke run: a few steps, only that it runs and prints every part (no timing checked),
    # and that four changes of the view in one event-loop turn cost one render.
    add_test(NAME bench.slider_smoke
      COMMAND ${BASH} -c "${XVFB_RUN} -a -s '-screen 0 1280x1024x24' $<TARGET_FILE:fieldcal_bench_slider> --steps 4 --json | python3 -c 'import json,sys; d=json.load(sys.stdin); keys=(\"fit\",\"eval\",\"worker\",\"queue\",\"scene\",\"slots\",\"vtk_render\",\"present\",\"total\",\"drawing\",\"not_raster\",\"renders\",\"frames\"); assert d[\"nodes\"] == 144 and d[\"burst_renders\"] == 1 and d[\"steps\"] >= 1 and all(\"median_ms\" in d[k] and \"p90_ms\" in d[k] for k in keys), d'")
    # Two `xvfb-run -a` starting at once can pick the same display number; the user's
    # settings stay untouched.
    set_tests_properties(bench.slider_smoke PROPERTIES RESOURCE_LOCK xvfb TIMEOUT 180 LABELS gui
      ENVIRONMENT "XDG_CONFIG_HOME=${CMAKE_CURRENT_BINARY_DIR}/config;XDG_RUNTIME_DIR=${CMAKE_CURRENT_BINARY_DIR}/runtime")
  endif()
endif()
