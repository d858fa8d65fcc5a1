# fieldcal::sim: the physically modelled site simulator (docs/SIMULATOR.md), used by
# `fieldcal-cli simulate` and by the tests. It is a tool, not part of the runtime library
# that a tracker loop links, so it is static and never installed.
add_library(fieldcal_sim STATIC
  src/dipole.cpp
  src/room.cpp
  src/random.cpp
  src/tracker.cpp
  src/cave.cpp
  src/site.cpp
)
add_library(fieldcal::sim ALIAS fieldcal_sim)
set_target_properties(fieldcal_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(fieldcal_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fieldcal_sim PUBLIC fieldcal::internal)
fieldcal_warnings(fieldcal_sim)
