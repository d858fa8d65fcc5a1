# Baked tables (fieldcal::bake, fieldcal-cli bake): unit tests Bake*, the CLI tests bake.*.
add_executable(fieldcal_bake_tests test_bake.cpp)
target_link_libraries(fieldcal_bake_tests PRIVATE fieldcal::bake GTest::gtest_main)
fieldcal_warnings(fieldcal_bake_tests)
gtest_discover_tests(fieldcal_bake_tests DISCOVERY_TIMEOUT 60)

# VTK's MetaImage reader reads a baked .mha back (only where VTK is found: the GUI build).
find_package(VTK QUIET COMPONENTS IOImage CommonCore CommonDataModel)
if(VTK_FOUND)
  add_executable(fieldcal_bake_vtk_tests test_bake_vtk.cpp)
  target_link_libraries(fieldcal_bake_vtk_tests PRIVATE fieldcal::bake VTK::IOImage VTK::CommonCore
    VTK::CommonDataModel GTest::gtest_main)
  fieldcal_warnings(fieldcal_bake_vtk_tests)
  gtest_discover_tests(fieldcal_bake_vtk_tests DISCOVERY_TIMEOUT 60)
endif()

find_program(BASH bash REQUIRED)
foreach(script cli bad_inputs)
  add_test(NAME bake.${script}
    COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/${script}.sh $<TARGET_FILE:fieldcal-cli>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work-${script})
endforeach()
