# Sources of the physically modelled site simulator (issue 3); see docs/SIMULATOR.md.
set(FIELDCAL_SIM_SOURCES)
