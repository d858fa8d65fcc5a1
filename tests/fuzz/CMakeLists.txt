# Fuzzing (docs/RELIABILITY.md).
#  - Always (with the tests): fieldcal_replay_<target> runs each harness on its seed corpus
#    and on every input that once crashed it (regressions/<target>/), with any compiler.
#  - FIELDCAL_BUILD_FUZZERS=ON (clang; scripts/fuzz.sh): fieldcal_fuzz_<target>, the
#    libFuzzer binaries. Configure the whole tree with -fsanitize=fuzzer-no-link,address,
#    undefined in CMAKE_CXX_FLAGS so the core is instrumented too.
set(fieldcal_fuzz_targets snapshot tracks calibration open calibration_numbers)

foreach(t ${fieldcal_fuzz_targets})
  if(FIELDCAL_BUILD_TESTS)
    add_executable(fieldcal_replay_${t} fuzz_${t}.cpp replay_main.cpp)
    target_link_libraries(fieldcal_replay_${t} PRIVATE fieldcal::internal)
    fieldcal_warnings(fieldcal_replay_${t})
    add_test(NAME fuzz_replay_${t}
      COMMAND fieldcal_replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t}
              ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
  endif()
  if(FIELDCAL_BUILD_FUZZERS)
    if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
      message(FATAL_ERROR "FIELDCAL_BUILD_FUZZERS needs clang (libFuzzer); see scripts/fuzz.sh")
    endif()
    add_executable(fieldcal_fuzz_${t} fuzz_${t}.cpp)
    target_link_libraries(fieldcal_fuzz_${t} PRIVATE fieldcal::internal)
    target_compile_options(fieldcal_fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_options(fieldcal_fuzz_${t} PRIVATE -fsanitize=fuzzer)
    fieldcal_warnings(fieldcal_fuzz_${t})
  endif()
endforeach()

if(FIELDCAL_BUILD_TESTS)
  # Hostile calibration files through the C API, with time and memory measured.
  add_executable(fieldcal_hostile_tests test_hostile_calibration.cpp)
  target_include_directories(fieldcal_hostile_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
  target_link_libraries(fieldcal_hostile_tests PRIVATE fieldcal::internal nlohmann_json::nlohmann_json
    GTest::gtest_main)
  fieldcal_warnings(fieldcal_hostile_tests)
  gtest_discover_tests(fieldcal_hostile_tests DISCOVERY_TIMEOUT 60)
endif()
