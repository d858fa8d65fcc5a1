# The shared correction core. Eigen, nlohmann_json and the standard
# library only: no Qt, no VTK (the layering rule in docs/ARCHITECTURE.md).
configure_file(include/fieldcal/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/fieldcal/version.h @ONLY)

# One set of objects, compiled once with hidden visibility, serves two libraries:
#  - fieldcal::core (libfieldcal.so): the supported runtime library that a tracker loop
#    links. Only what is marked FIELDCAL_EXPORT in the installed headers is visible.
#  - fieldcal::internal (static): the same code with every in-tree header, for the CLI,
#    the desktop app, the simulator and the tests, which use more than the supported API.
add_library(fieldcal_objects OBJECT
  # base/: errors, units, rotations, file helpers, geometry
  src/base/errors.cpp
  src/base/units.cpp
  src/base/rotation.cpp
  src/base/io_util.cpp
  src/base/memory_policy.cpp
  src/base/sha256.cpp
  src/base/convex_hull.cpp
  # model/: kernels, the model and its specification, the fit and its solver
  src/model/kernel.cpp
  src/model/fit.cpp
  src/model/fit_problem.cpp
  src/model/fit_system.cpp
  src/model/leave_one_out.cpp
  src/model/model_names.cpp
  src/model/model_eval.cpp
  src/model/local_fit.cpp
  src/model/saddle_solver.cpp
  src/model/model_spec.cpp
  src/model/model_options.cpp
  src/model/simple_models.cpp
  # runtime/: the corrector a tracker loop calls
  src/runtime/corrector.cpp
  src/runtime/reading_checks.cpp
  # io/: snapshot and tracks files, the calibration file
  src/io/csv_table.cpp
  src/io/snapshot.cpp
  src/io/snapshot_problem.cpp
  src/io/tracks.cpp
  src/io/calibration.cpp
  src/io/calibration_json_guard.cpp
  src/io/calibration_reader.cpp
  src/io/calibration_checks.cpp
  # quality/: where to trust a correction, how straight tracks come out, two snapshots
  src/quality/reading_quality.cpp
  src/quality/evaluate.cpp
  src/quality/compare.cpp
  # select/: cross-validation and the choice of the model
  src/select/kfold.cpp
  src/select/r2_select.cpp
  src/select/free_parameter.cpp
  src/select/model_select.cpp
  src/select/recommended_fit.cpp
  src/select/fit_threads.cpp
  src/select/local_recommended.cpp
  src/select/trust_map.cpp
  # capi/: the C API (fieldcal/fieldcal.h)
  src/capi/c_api.cpp
)
set_target_properties(fieldcal_objects PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  DEFINE_SYMBOL fieldcal_EXPORTS)
target_compile_definitions(fieldcal_objects PRIVATE fieldcal_EXPORTS)
include(GenerateExportHeader)
generate_export_header(fieldcal_objects BASE_NAME fieldcal
  EXPORT_MACRO_NAME FIELDCAL_EXPORT
  EXPORT_FILE_NAME ${CMAKE_CURRENT_BINARY_DIR}/include/fieldcal/fieldcal_export.h)
set(FIELDCAL_CORE_INCLUDES
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
target_include_directories(fieldcal_objects PUBLIC ${FIELDCAL_CORE_INCLUDES} PRIVATE src)
target_link_libraries(fieldcal_objects PUBLIC Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
# -fopenmp-simd lets `#pragma omp simd reduction` vectorise the corrector's direct sum
# without -ffast-math (no OpenMP runtime is linked); -fno-math-errno lets sqrt vectorise
# (the core never reads errno after a math call).
target_compile_options(fieldcal_objects PRIVATE -fopenmp-simd -fno-math-errno)
# LAPACK serves the fits' dense factorisations (model/saddle_solver.cpp). It is linked
# privately: the C API's header needs nothing of it, and a host that never fits only
# carries an idle OpenBLAS thread.
if(FIELDCAL_USE_LAPACK)
  target_compile_definitions(fieldcal_objects PRIVATE FIELDCAL_HAVE_LAPACK=1)
else()
  target_compile_definitions(fieldcal_objects PRIVATE FIELDCAL_HAVE_LAPACK=0)
endif()
# Clang reports an `omp simd` loop it could not vectorise as a warning (an error in CI):
# the general-mu kernel calls pow, and sanitizer/fuzzer builds disable vectorisation.
# The pragma is a request, so that is expected there.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  target_compile_options(fieldcal_objects PRIVATE -Wno-pass-failed)
endif()
fieldcal_warnings(fieldcal_objects)

add_library(fieldcal_core SHARED $<TARGET_OBJECTS:fieldcal_objects>)
# In the tree both names mean the library with the C++ API (Eigen). Installed, the
# exported target is fieldcal::c (the C API: no Eigen needed), and fieldcal::core is
# fieldcal::c plus Eigen, made by fieldcalConfig.cmake when Eigen is there.
add_library(fieldcal::core ALIAS fieldcal_core)
add_library(fieldcal::c ALIAS fieldcal_core)
# SONAME policy (docs/ARCHITECTURE.md "Versions and the SONAME"): the SONAME is
# libfieldcal.so.<ABI>, and the ABI number is raised (with the version node in
# libfieldcal.map) whenever an exported symbol is removed or changes meaning, or a type in
# an installed header changes layout. Additions only raise the release version.
set(FIELDCAL_ABI_VERSION 1)
set_target_properties(fieldcal_core PROPERTIES
  OUTPUT_NAME fieldcal
  VERSION ${PROJECT_VERSION}
  SOVERSION ${FIELDCAL_ABI_VERSION}
  EXPORT_NAME c)
target_include_directories(fieldcal_core PUBLIC ${FIELDCAL_CORE_INCLUDES}
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(fieldcal_core PUBLIC $<BUILD_INTERFACE:Eigen3::Eigen> PRIVATE Threads::Threads
  $<$<BOOL:${FIELDCAL_USE_LAPACK}>:LAPACK::LAPACK>)
target_link_options(fieldcal_core PRIVATE
  -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/libfieldcal.map)
set_property(TARGET fieldcal_core APPEND PROPERTY LINK_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/libfieldcal.map)

add_library(fieldcal_internal STATIC $<TARGET_OBJECTS:fieldcal_objects>)
add_library(fieldcal::internal ALIAS fieldcal_internal)
target_include_directories(fieldcal_internal PUBLIC ${FIELDCAL_CORE_INCLUDES})
target_link_libraries(fieldcal_internal PUBLIC Eigen3::Eigen Threads::Threads
  $<$<BOOL:${FIELDCAL_USE_LAPACK}>:LAPACK::LAPACK>)

# Peers' tables in (import/) and out (bake/): static libraries for the tools only, not part
# of libfieldcal.so and not installed.
add_subdirectory(src/import)
add_subdirectory(src/bake)

# ---- install: headers, library, CMake package, pkg-config ----
include(CMakePackageConfigHelpers)
# Install components = the Debian packages of cmake/Packaging.cmake: runtime (the shared
# library: libfieldcal), dev (headers, the .so link, CMake package, pkg-config:
# libfieldcal-dev).
install(TARGETS fieldcal_core EXPORT fieldcalTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime NAMELINK_COMPONENT dev
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# Only the supported headers: the C API, and the C++ types a host program needs to load a
# calibration and correct readings with it. The rest of include/ is for the tools.
set(FIELDCAL_PUBLIC_HEADERS
  fieldcal.h
  base/errors.h
  base/units.h
  model/kernel.h
  model/model.h
  model/model_spec.h
  model/selection_record.h
  runtime/corrector.h
  io/calibration.h
  quality/reading_quality.h)
foreach(h ${FIELDCAL_PUBLIC_HEADERS})
  get_filename_component(dir ${h} DIRECTORY)
  install(FILES include/fieldcal/${h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fieldcal/${dir}
    COMPONENT dev)
endforeach()
set(FIELDCAL_PUBLIC_HEADERS ${FIELDCAL_PUBLIC_HEADERS} PARENT_SCOPE)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/fieldcal/version.h
  ${CMAKE_CURRENT_BINARY_DIR}/include/fieldcal/fieldcal_export.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fieldcal COMPONENT dev)
install(EXPORT fieldcalTargets NAMESPACE fieldcal:: FILE fieldcalTargets.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fieldcal COMPONENT dev)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/fieldcalConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/fieldcalConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fieldcal)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/fieldcalConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fieldcalConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/fieldcalConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fieldcal COMPONENT dev)
# pkg-config: fieldcal.pc is the C API (Cflags: the include directory only, as the C header
# needs nothing else); fieldcal-cxx.pc adds Eigen for the C++ headers. Both are relocatable:
# the prefix is found from the .pc file's own place (${pcfiledir}), so an install with
# `cmake --install build --prefix DIR`, or a package unpacked anywhere, is found as it lies.
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  # An absolute libdir cannot be related to a prefix chosen at install time.
  set(FIELDCAL_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
  set(FIELDCAL_PC_LIBDIR "${CMAKE_INSTALL_LIBDIR}")
else()
  string(REGEX REPLACE "[^/]+" ".." up "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
  set(FIELDCAL_PC_PREFIX "\${pcfiledir}/${up}")
  set(FIELDCAL_PC_LIBDIR "\${prefix}/${CMAKE_INSTALL_LIBDIR}")
endif()
foreach(pc fieldcal fieldcal-cxx)
  configure_file(${PROJECT_SOURCE_DIR}/cmake/${pc}.pc.in ${CMAKE_CURRENT_BINARY_DIR}/${pc}.pc @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/${pc}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig
    COMPONENT dev)
endforeach()
