# placeholder until the serve helper writes this target
add_library(fieldcal_serve STATIC cmd_serve.cpp)
target_link_libraries(fieldcal_serve PRIVATE fieldcal_cli_lib)
