# Debian packages: `cpack -G DEB` in a build directory writes one package per install
# component (docs/ARCHITECTURE.md "Packages"):
#   libfieldcal      runtime  the shared library (libfieldcal.so.1)
#   libfieldcal-dev  dev      headers, the .so link, CMake package, pkg-config files
#   fieldcal-cli     cli      the command-line tool
#   fieldcal         gui      the desktop application, its guide, icon and sample sites
# Dependencies on Debian's libraries come from dpkg-shlibdeps (what the binaries really
# link); the dev package depends on the same version of the library.
set(CPACK_PACKAGE_NAME fieldcal)
set(CPACK_PACKAGE_VENDOR "fieldcal")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "Distortion correction for electromagnetic position trackers")
set(CPACK_PACKAGE_CONTACT "fieldcal maintainers <maintainers@fieldcal.invalid>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_GROUPING ONE_PER_GROUP)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# libfieldcal.so.1 is ours: dpkg-shlibdeps finds it in the build, not in a package.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS ${PROJECT_BINARY_DIR}/core)
set(CPACK_DEBIAN_ENABLE_COMPONENT_DEPENDS ON)

set(CPACK_COMPONENTS_ALL runtime dev cli)
if(FIELDCAL_BUILD_GUI)
  list(APPEND CPACK_COMPONENTS_ALL gui)
endif()

set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME libfieldcal)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SECTION libs)
set(CPACK_COMPONENT_RUNTIME_DESCRIPTION
  "fieldcal runtime library\n Corrects the readings of a Polhemus or Ascension tracker with a\n calibration file that fieldcal wrote; C and C++ API, thread-safe, no allocation\n per reading.")

set(CPACK_DEBIAN_DEV_PACKAGE_NAME libfieldcal-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_COMPONENT_DEV_DEPENDS runtime)
# The C API needs nothing more; the C++ headers use Eigen.
set(CPACK_DEBIAN_DEV_PACKAGE_SUGGESTS "libeigen3-dev (>= 3.3), pkg-config")
set(CPACK_COMPONENT_DEV_DESCRIPTION
  "fieldcal runtime library, development files\n Headers of the C API (fieldcal/fieldcal.h) and the C++ API, the CMake package\n (find_package(fieldcal): fieldcal::c, fieldcal::core) and pkg-config files\n (fieldcal, fieldcal-cxx). The C++ API needs libeigen3-dev.")

set(CPACK_DEBIAN_CLI_PACKAGE_NAME fieldcal-cli)
set(CPACK_DEBIAN_CLI_PACKAGE_SECTION science)
set(CPACK_COMPONENT_CLI_DESCRIPTION
  "fieldcal command-line tool\n Fits a snapshot of a tracker's field, corrects readings, compares snapshots,\n imports and bakes peers' tables, and serves corrected poses over OpenIGTLink.")

set(CPACK_DEBIAN_GUI_PACKAGE_NAME fieldcal)
set(CPACK_DEBIAN_GUI_PACKAGE_SECTION science)
set(CPACK_COMPONENT_GUI_DESCRIPTION
  "fieldcal desktop application\n Inspects a site's distortion in 3D, compares snapshots, chooses the model and\n exports the calibration file. Includes sample sites and the user guide.")

include(CPack)
