# Tests that run the real fieldcal-cli binary.
add_executable(fieldcal_cli_reference_tests test_cli_reference.cpp)
target_include_directories(fieldcal_cli_reference_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
target_link_libraries(fieldcal_cli_reference_tests PRIVATE fieldcal::internal GTest::gtest_main)
target_compile_definitions(fieldcal_cli_reference_tests PRIVATE
  FIELDCAL_CLI="$<TARGET_FILE:fieldcal-cli>")
fieldcal_warnings(fieldcal_cli_reference_tests)
gtest_discover_tests(fieldcal_cli_reference_tests DISCOVERY_TIMEOUT 60)

find_program(BASH bash REQUIRED)
foreach(script bad_inputs pipeline streaming trustmap hostile_files hostile_loader hostile_csv hostile_fit)
  add_test(NAME cli.${script}
    COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/${script}.sh $<TARGET_FILE:fieldcal-cli>
            ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work-${script})
endforeach()

# The signal during a write is injected from outside the shipped binary: a test-only
# LD_PRELOAD library (signal_in_write_shim.c) raises SIGINT after the first write to a
# temporary file. fieldcal-cli carries no fault-injection code of its own.
add_library(fieldcal_signal_in_write_shim MODULE signal_in_write_shim.c)
target_link_libraries(fieldcal_signal_in_write_shim PRIVATE ${CMAKE_DL_LIBS})
add_test(NAME cli.interrupt
  COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/interrupt.sh $<TARGET_FILE:fieldcal-cli>
          ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work-interrupt
          $<TARGET_FILE:fieldcal_signal_in_write_shim>)

# The local fit past the dense limit (a 19 600-node snapshot, about 10 s).
add_test(NAME cli.local_fit
  COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/local_fit.sh $<TARGET_FILE:fieldcal-cli>
          ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work-local_fit)

# A C program built against the installed package, through find_package and pkg-config.
add_test(NAME consumer.c_api_installed
  COMMAND ${BASH} ${PROJECT_SOURCE_DIR}/tests/consumer/run_consumer_test.sh
          ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/tests/consumer
          ${CMAKE_CURRENT_BINARY_DIR}/work-consumer $<TARGET_FILE:fieldcal-cli>)
set_tests_properties(consumer.c_api_installed PROPERTIES TIMEOUT 300)


# No test machinery in what ships: no FIELDCAL_TEST_ name in the programs (issue 24; the
# interrupt test injects its signal from outside, through the LD_PRELOAD library above).
set(shipped $<TARGET_FILE:fieldcal-cli>)
if(TARGET fieldcal)
  list(APPEND shipped $<TARGET_FILE:fieldcal>)
endif()
add_test(NAME cli.no_test_hooks_in_shipped_programs
  COMMAND ${BASH} -c "for f in \"$@\"; do if grep -a -q FIELDCAL_TEST_ \"$f\"; then echo \"$f names FIELDCAL_TEST_\"; exit 1; fi; done; echo \"no FIELDCAL_TEST_ in: $*\"" _ ${shipped})
