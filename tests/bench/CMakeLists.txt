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
