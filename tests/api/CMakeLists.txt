# libfieldcal.so exports exactly the supported API (check_exports.sh), and that API (the
# installed headers) is documented: Doxygen runs over them
# and every undocumented declaration is a warning, which fails the test. The same
# configuration builds the HTML reference: `cmake --build build --target docs`.
add_test(NAME api.exports_only_the_supported_api
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_exports.sh $<TARGET_FILE:fieldcal_core>
          ${PROJECT_SOURCE_DIR}/docs/ARCHITECTURE.md)

find_package(Doxygen QUIET)
if(NOT DOXYGEN_FOUND)
  message(STATUS "doxygen not found: the API documentation test is skipped")
  return()
endif()
set(FIELDCAL_DOXYGEN_OUT ${PROJECT_BINARY_DIR}/docs/api)
set(FIELDCAL_DOXYGEN_INPUT "")
foreach(h ${FIELDCAL_PUBLIC_HEADERS})
  string(APPEND FIELDCAL_DOXYGEN_INPUT " ${PROJECT_SOURCE_DIR}/core/include/fieldcal/${h}")
endforeach()
configure_file(${PROJECT_SOURCE_DIR}/docs/api/Doxyfile.in ${FIELDCAL_DOXYGEN_OUT}/Doxyfile @ONLY)
add_custom_target(docs
  COMMAND ${CMAKE_COMMAND} -E make_directory ${FIELDCAL_DOXYGEN_OUT}
  COMMAND ${DOXYGEN_EXECUTABLE} ${FIELDCAL_DOXYGEN_OUT}/Doxyfile
  COMMENT "API reference in ${FIELDCAL_DOXYGEN_OUT}/html")
add_test(NAME api.public_headers_documented
  COMMAND ${CMAKE_COMMAND} -DDOXYGEN=${DOXYGEN_EXECUTABLE} -DDOXYFILE=${FIELDCAL_DOXYGEN_OUT}/Doxyfile
          -DOUT=${FIELDCAL_DOXYGEN_OUT} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_doxygen.cmake)
