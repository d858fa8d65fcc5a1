# The desktop application's libraries (docs/ARCHITECTURE.md, "The layering rule"). Two layers:
#   fieldcal_ui_model — the document/controller (Qt Core, no widgets) and the scene
#                       builders that turn core data into vtkPolyData (no window);
#   fieldcal_ui       — widgets and the main window (Qt Widgets + VTK rendering).
# Everything computed comes from the core (fieldcal::internal); nothing here re-implements its math.
find_package(Qt5 5.12 REQUIRED COMPONENTS Core Gui Widgets Concurrent)
set(FIELDCAL_VTK_COMPONENTS
  CommonCore CommonDataModel CommonColor FiltersCore FiltersGeneral FiltersSources
  IOXML IOImage ImagingCore
  RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation InteractionStyle
  GUISupportQt)
# For app/gui and tests/ui, which find VTK again (its imported targets are per directory).
set(FIELDCAL_VTK_COMPONENTS ${FIELDCAL_VTK_COMPONENTS} PARENT_SCOPE)
find_package(VTK 9.1 REQUIRED COMPONENTS ${FIELDCAL_VTK_COMPONENTS})

add_library(fieldcal_ui_model STATIC
  document.cpp
  document_open.cpp
  document_spec.cpp
  document_export.cpp
  document_text.h
  document.h
  latest_job.h
  file_peek.cpp
  file_peek.h
  fit_state.h
  scene_builders.cpp
  scene_builders.h
  exports.cpp
  exports.h
)
set_target_properties(fieldcal_ui_model PROPERTIES AUTOMOC ON POSITION_INDEPENDENT_CODE ON)
target_include_directories(fieldcal_ui_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fieldcal_ui_model PUBLIC fieldcal::internal fieldcal::import Qt5::Core Qt5::Concurrent
  VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore VTK::FiltersSources VTK::IOXML)
fieldcal_warnings(fieldcal_ui_model)

add_library(fieldcal_ui STATIC
  distortion_view.cpp
  distortion_view_layers.cpp
  distortion_view.h
  plot_widget.cpp
  plot_widget.h
  control_panel.cpp
  control_panel_boxes.cpp
  control_panel_models.cpp
  control_panel_spec.cpp
  control_panel.h
  panel_text.h
  plot_panel.cpp
  plot_panel.h
  busy_indicator.cpp
  busy_indicator.h
  main_window.cpp
  main_window_open.cpp
  main_window_export.cpp
  main_window_menus.cpp
  main_window_settings.cpp
  layer_keys.h
  main_window.h
  window_grab.cpp
  window_grab.h
  sample_data.cpp
  recent_files.cpp
  node_table.cpp
  node_table.h
  wheel_guard.cpp
  wheel_guard.h
  recent_files.h
  sample_data.h
  ${PROJECT_SOURCE_DIR}/resources/fieldcal.qrc
)
set_target_properties(fieldcal_ui PROPERTIES AUTOMOC ON AUTORCC ON POSITION_INDEPENDENT_CODE ON)
target_include_directories(fieldcal_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(fieldcal_ui PRIVATE
  FIELDCAL_SOURCE_SAMPLES="${PROJECT_SOURCE_DIR}/resources/samples"
  FIELDCAL_SOURCE_DOCS="${PROJECT_SOURCE_DIR}/docs"
  FIELDCAL_INSTALL_DOCS_REL="../${CMAKE_INSTALL_DOCDIR}"
  FIELDCAL_INSTALL_SAMPLES_REL="../${CMAKE_INSTALL_DATADIR}/fieldcal/samples")
target_link_libraries(fieldcal_ui PUBLIC fieldcal_ui_model Qt5::Widgets ${VTK_LIBRARIES})
fieldcal_warnings(fieldcal_ui)

vtk_module_autoinit(TARGETS fieldcal_ui_model fieldcal_ui MODULES ${VTK_LIBRARIES})

# AUTOMOC/AUTORCC output is generated code: keep the project's strict warnings off it.
foreach(t fieldcal_ui_model fieldcal_ui)
  set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/${t}_autogen/mocs_compilation.cpp
    PROPERTIES COMPILE_OPTIONS "-Wno-old-style-cast;-Wno-useless-cast;-Wno-conversion")
endforeach()
