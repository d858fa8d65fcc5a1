# Concurrency test: one Corrector and one C API handle shared by many threads. Meaningful
# under ThreadSanitizer (scripts/sanitize.sh builds it in build-tsan); correct results are
# checked in every build. Suppressions for third-party code: tests/sanitize/*.supp.
add_executable(fieldcal_concurrency_tests test_concurrent_correct.cpp)
target_include_directories(fieldcal_concurrency_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
target_link_libraries(fieldcal_concurrency_tests PRIVATE fieldcal::internal GTest::gtest_main Threads::Threads)
fieldcal_warnings(fieldcal_concurrency_tests)
gtest_discover_tests(fieldcal_concurrency_tests DISCOVERY_TIMEOUT 60)
