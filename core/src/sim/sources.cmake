# Sources of the physically modelled site simulator (issue 3); see docs/SIMULATOR.md.
set(FIELDCAL_SIM_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sim/dipole.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sim/room.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sim/random.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sim/tracker.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sim/cave.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sim/site.cpp
)
