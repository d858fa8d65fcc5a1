# Runs Doxygen and fails when it warns (an undocumented public declaration, a bad
# \param name): the warnings are printed with the header's file and line.
file(MAKE_DIRECTORY ${OUT})
file(REMOVE ${OUT}/warnings.log)
execute_process(COMMAND ${DOXYGEN} ${DOXYFILE} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "doxygen failed (exit ${rc})")
endif()
file(READ ${OUT}/warnings.log warnings)
string(STRIP "${warnings}" warnings)
if(NOT warnings STREQUAL "")
  message(FATAL_ERROR "the public API has undocumented or mis-documented declarations:\n${warnings}")
endif()
message(STATUS "every public declaration is documented")
