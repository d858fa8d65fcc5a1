# Baked tables (fieldcal-cli bake): the calibration sampled on a regular grid in what
# runtimes that cannot link fieldcal load (docs/FORMATS.md "Baked tables"). A static
# library for the tools only, not part of libfieldcal.so.
add_library(fieldcal_bake STATIC
  grid.cpp
  field.cpp
  bake_table.cpp
  interpolation_error.cpp
  write_covise.cpp
  write_vrjuggler.cpp
  write_mha.cpp
)
add_library(fieldcal::bake ALIAS fieldcal_bake)
target_link_libraries(fieldcal_bake PUBLIC fieldcal::internal PRIVATE Threads::Threads)
fieldcal_warnings(fieldcal_bake)
