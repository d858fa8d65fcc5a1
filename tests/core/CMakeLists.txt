# Unit tests of the correction core (GoogleTest), against independent ground truth.
add_executable(fieldcal_core_tests
  test_csv.cpp
  test_fit.cpp
  test_fit_large.cpp
  test_saddle_solver.cpp
  test_corrector.cpp
  test_calibration.cpp
  test_calibration_keys.cpp
  test_enum_names.cpp
  test_r2_select.cpp
  test_free_parameter.cpp
  test_model_select.cpp
  test_select_progress.cpp
  test_recommended_fit.cpp
  test_model_options.cpp
  test_measured_sets.cpp
  test_orientation.cpp
  test_quality.cpp
  test_trust_map.cpp
  test_evaluate_compare.cpp
  test_c_api.cpp
  test_io_util.cpp
  test_local_fit.cpp
  test_parallel.cpp
)
# core/src: test_saddle_solver.cpp tests the internal dense solver directly.
target_include_directories(fieldcal_core_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/common
  ${PROJECT_SOURCE_DIR}/core/src)
# The bundled measured snapshots (test_measured_sets.cpp).
target_compile_definitions(fieldcal_core_tests PRIVATE FIELDCAL_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/resources/samples")
target_link_libraries(fieldcal_core_tests PRIVATE fieldcal::internal GTest::gtest_main Threads::Threads)
fieldcal_warnings(fieldcal_core_tests)
gtest_discover_tests(fieldcal_core_tests DISCOVERY_TIMEOUT 60)

# The fit's Eigen path at every size (FIELDCAL_NO_LAPACK=1: what a build without LAPACK runs).
add_test(NAME core.fit_without_lapack
  COMMAND fieldcal_core_tests --gtest_filter=Fit*:FitLarge*:SaddleSolver*:R2Select*:Calibration*:CliReference*)
set_tests_properties(core.fit_without_lapack PROPERTIES ENVIRONMENT "FIELDCAL_NO_LAPACK=1")
