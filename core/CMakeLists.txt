# fieldcal::core — the shared correction core. Eigen, nlohmann_json and the standard
# library only: no Qt, no VTK (the layering rule in docs/ARCHITECTURE.md).
configure_file(include/fieldcal/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/fieldcal/version.h @ONLY)

# The site simulator's sources are listed in their own file (src/sim/sources.cmake).
set(FIELDCAL_SIM_SOURCES "")
include(${CMAKE_CURRENT_SOURCE_DIR}/src/sim/sources.cmake OPTIONAL)

add_library(fieldcal_core SHARED
  src/errors.cpp
  src/units.cpp
  src/io_util.cpp
  src/sha256.cpp
  src/csv_table.cpp
  src/snapshot.cpp
  src/snapshot_problem.cpp
  src/tracks.cpp
  src/kernel.cpp
  src/rotation.cpp
  src/fit.cpp
  src/dense_lu.cpp
  src/corrector.cpp
  src/calibration.cpp
  src/r2_select.cpp
  src/model_spec.cpp
  src/kfold.cpp
  src/simple_models.cpp
  src/model_select.cpp
  src/recommended_fit.cpp
  src/quality.cpp
  src/trust_map.cpp
  src/evaluate.cpp
  src/compare.cpp
  src/c_api.cpp
  ${FIELDCAL_SIM_SOURCES}
)
add_library(fieldcal::core ALIAS fieldcal_core)
set_target_properties(fieldcal_core PROPERTIES
  OUTPUT_NAME fieldcal
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  CXX_VISIBILITY_PRESET default
  EXPORT_NAME core)
target_include_directories(fieldcal_core
  PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE src)
target_link_libraries(fieldcal_core PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json Threads::Threads ${CMAKE_DL_LIBS})
# -fopenmp-simd lets `#pragma omp simd reduction` vectorise the corrector's direct sum
# without -ffast-math (no OpenMP runtime is linked); -fno-math-errno lets sqrt vectorise
# (the core never reads errno after a math call).
target_compile_options(fieldcal_core PRIVATE -fopenmp-simd -fno-math-errno)
# Clang reports an `omp simd` loop it could not vectorise as a warning (an error in CI):
# the general-mu kernel calls pow, and sanitizer/fuzzer builds disable vectorisation.
# The pragma is a request, so that is expected there.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  target_compile_options(fieldcal_core PRIVATE -Wno-pass-failed)
endif()
fieldcal_warnings(fieldcal_core)

# ---- install: headers, library, CMake package, pkg-config ----
include(CMakePackageConfigHelpers)
install(TARGETS fieldcal_core EXPORT fieldcalTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/fieldcal DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/fieldcal/version.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fieldcal)
install(EXPORT fieldcalTargets NAMESPACE fieldcal:: FILE fieldcalTargets.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fieldcal)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/fieldcalConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/fieldcalConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fieldcal)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/fieldcalConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fieldcalConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/fieldcalConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fieldcal)
configure_file(${PROJECT_SOURCE_DIR}/cmake/fieldcal.pc.in ${CMAKE_CURRENT_BINARY_DIR}/fieldcal.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fieldcal.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
