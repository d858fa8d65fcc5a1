# Peers' measured tables in (fieldcal-cli import): VR Juggler CalibrationTable XML, COVISE
# calib.asc, 3D Slicer .fcsv pairs. A static library for the tools; not part of
# libfieldcal.so. libexpat reads the XML (line numbers for messages, DTDs refused).
find_package(EXPAT REQUIRED)
add_library(fieldcal_import STATIC
  text_util.cpp
  detect.cpp
  vrjuggler.cpp
  covise.cpp
  fcsv.cpp
  import.cpp
)
add_library(fieldcal::import ALIAS fieldcal_import)
target_link_libraries(fieldcal_import PUBLIC fieldcal::internal PRIVATE EXPAT::EXPAT)
fieldcal_warnings(fieldcal_import)
