# fieldcal-cli: thin command-line front end over the core (fieldcal::internal).
# CLI11 (header-only; Debian libcli11-dev) parses every subcommand's command line.
find_package(CLI11 CONFIG REQUIRED)

add_library(fieldcal_cli_lib STATIC
  command_line.cpp
  cmd_fit.cpp
  fit_interrupt.cpp
  progress_line.cpp
  cmd_correct.cpp
  correct_stream.cpp
  cmd_evaluate.cpp
  cmd_compare.cpp
  cmd_trustmap.cpp
  cmd_simulate.cpp
  cmd_import.cpp
  cmd_bake.cpp
)
target_include_directories(fieldcal_cli_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fieldcal_cli_lib PUBLIC fieldcal::internal fieldcal::sim fieldcal::import fieldcal::bake CLI11::CLI11
  PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
fieldcal_warnings(fieldcal_cli_lib)

# serve/: the OpenIGTLink proxy, the only part that links OpenIGTLink (the core stays free of it).
add_subdirectory(serve)

add_executable(fieldcal-cli main.cpp)
target_link_libraries(fieldcal-cli PRIVATE fieldcal_cli_lib fieldcal_serve)
set_target_properties(fieldcal-cli PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
fieldcal_warnings(fieldcal-cli)
install(TARGETS fieldcal-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT cli)
