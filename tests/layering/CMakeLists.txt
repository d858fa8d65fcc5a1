# The include rules of docs/ARCHITECTURE.md, checked on the source tree.
add_test(NAME layering.include_rules
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py ${PROJECT_SOURCE_DIR})
# The checker itself must catch an upward include (and an installed header that includes
# one that is not installed): a tree made to break both.
add_test(NAME layering.catches_an_upward_include
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py ${CMAKE_CURRENT_SOURCE_DIR}/upward_include)
set_tests_properties(layering.catches_an_upward_include PROPERTIES
  PASS_REGULAR_EXPRESSION "model/ includes fieldcal/select/chooser.h from select/, a room above it")
# No function in core/, ui/ or app/ is over 100 lines (issue 24); prints the ten longest.
add_test(NAME layering.function_lengths
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/function_lengths.py ${PROJECT_SOURCE_DIR} --limit 100)
