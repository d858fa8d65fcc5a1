# Tests of the site simulator (docs/SIMULATOR.md).
add_executable(fieldcal_sim_tests
  test_dipole.cpp
  test_tracker.cpp
  test_site.cpp
)
target_link_libraries(fieldcal_sim_tests PRIVATE fieldcal::sim GTest::gtest_main)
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

# The simulator's acceptance check (docs/SIMULATOR.md): on the bundled sites, the
# recommended default fit cuts the largest straight-line deviation at least 4x.
if(TARGET fieldcal-cli)
  foreach(site ac dc ac-repeat)
    add_test(NAME sim.bundled_${site}_correction_4x
      COMMAND ${CMAKE_COMMAND}
        -DCLI=$<TARGET_FILE:fieldcal-cli>
        -DSAMPLES=${PROJECT_SOURCE_DIR}/resources/samples
        -DWORK=${CMAKE_CURRENT_BINARY_DIR}/bundled_correction
        -DSITE=${site} -DMIN_FACTOR=4
        -P ${CMAKE_CURRENT_SOURCE_DIR}/bundled_correction.cmake)
  endforeach()
endif()

if(TARGET fieldcal-cli)
  add_test(NAME sim.cli_simulate
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_simulate.sh $<TARGET_FILE:fieldcal-cli>
      ${CMAKE_CURRENT_BINARY_DIR}/cli_simulate)
endif()
