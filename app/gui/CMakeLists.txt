# fieldcal: the desktop application, a thin main() over fieldcal_ui.
# VTK's and Qt's imported targets are directory-scoped: find them here too.
find_package(Qt5 5.12 REQUIRED COMPONENTS Widgets)
find_package(VTK 9.1 REQUIRED COMPONENTS ${FIELDCAL_VTK_COMPONENTS})
add_executable(fieldcal main.cpp options.cpp startup_model.cpp headless.cpp)
target_link_libraries(fieldcal PRIVATE fieldcal_ui)
fieldcal_warnings(fieldcal)
vtk_module_autoinit(TARGETS fieldcal MODULES ${VTK_LIBRARIES})
set_target_properties(fieldcal PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS fieldcal RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT gui)
# Help > User Guide opens the installed guide (with its screenshots).
install(FILES ${PROJECT_SOURCE_DIR}/docs/USER_GUIDE.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT gui)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/images DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT gui)
install(FILES ${PROJECT_SOURCE_DIR}/resources/fieldcal.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications COMPONENT gui)
install(FILES ${PROJECT_SOURCE_DIR}/resources/icons/fieldcal.svg
  DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps COMPONENT gui)
if(EXISTS ${PROJECT_SOURCE_DIR}/resources/samples)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/resources/samples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/fieldcal/samples COMPONENT gui
    FILES_MATCHING PATTERN "*.csv" PATTERN "*.md" PATTERN "License.txt")  # the measured sets' licences
endif()
