# fieldcal-cli import (issue 15, item 2): the parsers on tables written from the formats'
# published descriptions, and the command on a simulated site and on bad inputs.
add_executable(fieldcal_import_tests test_import.cpp)
target_link_libraries(fieldcal_import_tests PRIVATE fieldcal::import GTest::gtest_main)
fieldcal_warnings(fieldcal_import_tests)
gtest_discover_tests(fieldcal_import_tests TEST_PREFIX "import." DISCOVERY_TIMEOUT 60)

find_program(BASH bash REQUIRED)
add_test(NAME import.cli
  COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/cli_import.sh $<TARGET_FILE:fieldcal-cli>
          ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work-cli)
