# fieldcal-cli serve: the live correction proxy over OpenIGTLink (docs/USER_GUIDE.md
# "PlusServer -> fieldcal -> Slicer"). The only target that links OpenIGTLink; the core
# stays free of it (tests/layering/check_layers.py).
find_package(OpenIGTLink REQUIRED NO_MODULE)
find_library(FIELDCAL_OPENIGTLINK_LIBRARY NAMES ${OpenIGTLink_LIBRARIES} OpenIGTLink
  HINTS ${OpenIGTLink_LIBRARY_DIRS} REQUIRED)
if(NOT TARGET fieldcal_openigtlink)
  # One imported target for the proxy and its tests (tests/serve); headers as SYSTEM so
  # the project's warning set does not apply to them.
  add_library(fieldcal_openigtlink UNKNOWN IMPORTED GLOBAL)
  set_target_properties(fieldcal_openigtlink PROPERTIES
    IMPORTED_LOCATION "${FIELDCAL_OPENIGTLINK_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${OpenIGTLink_INCLUDE_DIRS}"
    INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${OpenIGTLink_INCLUDE_DIRS}")
endif()

add_library(fieldcal_serve STATIC
  cmd_serve.cpp
  wire.cpp
  message_correction.cpp
  calibration_holder.cpp
  latency.cpp
  net.cpp
  upstream.cpp
  downstream.cpp
)
target_include_directories(fieldcal_serve PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fieldcal_serve PRIVATE fieldcal_cli_lib fieldcal_openigtlink Threads::Threads)
fieldcal_warnings(fieldcal_serve)
