# placeholder until the bake helper writes this target
add_library(fieldcal_bake STATIC ${PROJECT_SOURCE_DIR}/core/src/base/units.cpp)
add_library(fieldcal::bake ALIAS fieldcal_bake)
target_link_libraries(fieldcal_bake PUBLIC fieldcal::internal)
