# placeholder until the import helper writes this target
add_library(fieldcal_import STATIC ${PROJECT_SOURCE_DIR}/core/src/base/units.cpp)
add_library(fieldcal::import ALIAS fieldcal_import)
target_link_libraries(fieldcal_import PUBLIC fieldcal::internal)
