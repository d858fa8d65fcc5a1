# The Debian packages (cmake/Packaging.cmake): cpack builds them from this build, they are
# unpacked into a scratch root, their dependencies are checked against what is installed,
# and a C host and a C++ host are built against the unpacked root (pkg-config and
# find_package) and must correct as the packaged fieldcal-cli does.
# Only where all four packages exist (the GUI is built; the sanitizer and Eigen-only
# builds do not build it).
if(FIELDCAL_BUILD_GUI)
  find_program(DPKG_DEB dpkg-deb)
  if(DPKG_DEB)
    add_test(NAME package.deb_install
      COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/deb_install.sh ${PROJECT_BINARY_DIR}
              ${PROJECT_SOURCE_DIR}/tests/consumer ${CMAKE_CURRENT_BINARY_DIR}/work)
    # cpack re-runs the install of every component: give it room on a loaded machine.
    set_tests_properties(package.deb_install PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
  endif()
endif()
