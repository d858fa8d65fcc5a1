# Tests of the site simulator (issue 3, docs/SIMULATOR.md).
add_executable(fieldcal_sim_tests
  test_dipole.cpp
  test_tracker.cpp
  test_site.cpp
)
target_link_libraries(fieldcal_sim_tests PRIVATE fieldcal::core GTest::gtest_main)
fieldcal_warnings(fieldcal_sim_tests)
gtest_discover_tests(fieldcal_sim_tests DISCOVERY_TIMEOUT 30)

# Regenerates the bundled sample site with the commands recorded in
# resources/samples/README.md and compares every file byte for byte.
if(TARGET fieldcal-cli)
  add_test(NAME sim.regenerate_bundled_samples
    COMMAND ${CMAKE_COMMAND}
      -DCLI=$<TARGET_FILE:fieldcal-cli>
      -DSAMPLES=${PROJECT_SOURCE_DIR}/resources/samples
      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/regenerated_samples
      -P ${CMAKE_CURRENT_SOURCE_DIR}/regenerate_samples.cmake)
endif()
