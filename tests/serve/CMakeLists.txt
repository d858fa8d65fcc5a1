# fieldcal-cli serve end to end (docs/USER_GUIDE.md "PlusServer -> fieldcal -> Slicer"):
# a fake tracker server and fake viewers written with OpenIGTLink around the real binary.
if(NOT TARGET fieldcal_openigtlink)
  return()
endif()

add_library(serve_test_fakes STATIC igtl_fakes.cpp)
target_include_directories(serve_test_fakes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(serve_test_fakes PUBLIC fieldcal_openigtlink Eigen3::Eigen Threads::Threads)
fieldcal_warnings(serve_test_fakes)

add_executable(fieldcal_serve_tests test_serve.cpp)
target_link_libraries(fieldcal_serve_tests PRIVATE serve_test_fakes GTest::gtest)
target_compile_definitions(fieldcal_serve_tests PRIVATE
  FIELDCAL_CLI="$<TARGET_FILE:fieldcal-cli>" SERVE_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")
fieldcal_warnings(fieldcal_serve_tests)
add_dependencies(fieldcal_serve_tests fieldcal-cli)

foreach(pair
    "correction:CorrectsTransformPositionTdata"
    "units_cm:UnitsCentimetre"
    "passthrough:PassesOtherMessagesByteForByte"
    "absurd_values:DropsReadingsBeyondAnyTrackersRange"
    "flag:FlagsReadingsOutsideTheTrustedRegion"
    "reconnect:ReconnectsToTheTracker"
    "two_viewers:OneViewerVanishingDoesNotDisturbTheOther"
    "slow_viewer:DropsAViewerThatDoesNotKeepUp"
    "reload:ReloadsTheCalibration"
    "cli:CommandLineErrors")
  string(REPLACE ":" ";" parts "${pair}")
  list(GET parts 0 name)
  list(GET parts 1 test)
  add_test(NAME serve.${name} COMMAND fieldcal_serve_tests --gtest_filter=Serve.${test})
  set_tests_properties(serve.${name} PROPERTIES TIMEOUT 60)
endforeach()

# The latency benchmark (not a test: no timing thresholds in tests). Run it by hand:
#   <build>/tests/serve/fieldcal_serve_bench <build>/app/cli/fieldcal-cli [seconds]
add_executable(fieldcal_serve_bench serve_bench.cpp)
target_link_libraries(fieldcal_serve_bench PRIVATE serve_test_fakes)
target_compile_definitions(fieldcal_serve_bench PRIVATE
  FIELDCAL_CLI="$<TARGET_FILE:fieldcal-cli>" SERVE_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work-bench")
fieldcal_warnings(fieldcal_serve_bench)
