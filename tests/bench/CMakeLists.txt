# Google Benchmark suites (no timing thresholds anywhere: these print, tests check).
if(NOT FIELDCAL_BUILD_BENCHMARKS)
  return()
endif()
find_package(benchmark REQUIRED)

add_executable(fieldcal_bench_core bench_core.cpp ${PROJECT_SOURCE_DIR}/app/cli/baseline_direct_sum.cpp)
set_source_files_properties(${PROJECT_SOURCE_DIR}/app/cli/baseline_direct_sum.cpp
  TARGET_DIRECTORY fieldcal_bench_core PROPERTIES COMPILE_OPTIONS "-O3;-march=native;-ffast-math")
target_include_directories(fieldcal_bench_core PRIVATE ${PROJECT_SOURCE_DIR}/tests/common ${PROJECT_SOURCE_DIR}/app/cli)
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
