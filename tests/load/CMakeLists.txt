# Under load (docs/RELIABILITY.md): readings through the CLI and the C API with constant
# memory. FIELDCAL_LOAD_READINGS sets the count (default 10 million; scripts/test.sh
# passes a smaller one in CI when the full run would be too slow there).
set(FIELDCAL_LOAD_READINGS 10000000 CACHE STRING "Readings corrected by the load test")
set(FIELDCAL_LOAD_MAX_RSS_MIB 64 CACHE STRING "Peak RSS allowed to fieldcal-cli correct under load")
add_executable(fieldcal_load_tools load_tools.cpp)
target_link_libraries(fieldcal_load_tools PRIVATE fieldcal::internal)
fieldcal_warnings(fieldcal_load_tools)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME load.ten_million_readings
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/load.py $<TARGET_FILE:fieldcal-cli>
          $<TARGET_FILE:fieldcal_load_tools> ${FIELDCAL_LOAD_READINGS} ${FIELDCAL_LOAD_MAX_RSS_MIB})
set_tests_properties(load.ten_million_readings PROPERTIES TIMEOUT 900)
add_test(NAME load.hostile_streams
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/streams.py $<TARGET_FILE:fieldcal-cli>
          ${FIELDCAL_LOAD_MAX_RSS_MIB})
set_tests_properties(load.hostile_streams PROPERTIES TIMEOUT 300)
