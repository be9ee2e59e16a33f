# isolab: the Qt 5 + VTK 9 desktop application.
# The layers are libraries so that tests link them without the window:
#   isolab_app_core  app/core    the document and its scene, sessions, background jobs, display defaults; Qt Core, no VTK
#   isolab_app_vtk   app/vtk     TriangleMesh -> vtkPolyData, SliceImage -> vtkImageData
#   isolab_app_ui    app/views, app/panels, app/gui/MainWindow   widgets
set(app_dir ${CMAKE_CURRENT_SOURCE_DIR}/..)

set(isolab_app_vtk_modules
  VTK::CommonCore VTK::CommonDataModel VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingAnnotation
  VTK::RenderingFreeType VTK::InteractionStyle VTK::InteractionWidgets VTK::GUISupportQt)

add_library(isolab_app_core STATIC
  ${app_dir}/core/BackgroundJob.cpp
  ${app_dir}/core/CommandLine.cpp
  ${app_dir}/core/DisplayDefaults.cpp
  ${app_dir}/core/Document.cpp
  ${app_dir}/core/PatientInfo.cpp
  ${app_dir}/core/SceneDocument.cpp
  ${app_dir}/core/SliceNavigation.cpp
  ${app_dir}/core/Session.cpp
  ${app_dir}/core/Settings.cpp
  ${app_dir}/core/ViewerState.cpp
  ${app_dir}/core/BackgroundJob.h
  ${app_dir}/core/Document.h)
set_target_properties(isolab_app_core PROPERTIES AUTOMOC ON)
target_include_directories(isolab_app_core PUBLIC ${app_dir})
target_link_libraries(isolab_app_core PUBLIC isolab::volume isolab::plugin_api Qt5::Core Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json isolab_warnings)
target_compile_definitions(isolab_app_core PRIVATE ISOLAB_VERSION="${PROJECT_VERSION}")

add_library(isolab_app_vtk STATIC ${app_dir}/vtk/VtkAdaptors.cpp)
target_include_directories(isolab_app_vtk PUBLIC ${app_dir})
target_link_libraries(isolab_app_vtk PUBLIC isolab::volume VTK::CommonCore VTK::CommonDataModel PRIVATE isolab_warnings)

add_library(isolab_app_ui STATIC
  ${app_dir}/views/SliceView.cpp
  ${app_dir}/views/SliceViewInteraction.cpp
  ${app_dir}/views/SliceViewOverlays.cpp
  ${app_dir}/views/SliceOverlay.cpp
  ${app_dir}/views/SurfaceView.cpp
  ${app_dir}/panels/DicomInfoPanel.cpp
  ${app_dir}/panels/GeometryReportPanel.cpp
  ${app_dir}/panels/MeasurementPanel.cpp
  ${app_dir}/panels/SurfacePanel.cpp
  ${app_dir}/gui/CsgEditor.cpp
  ${app_dir}/gui/MainWindow.cpp
  ${app_dir}/gui/MainWindowFiles.cpp
  ${app_dir}/gui/MainWindowLayout.cpp
  ${app_dir}/gui/MainWindowScreenshots.cpp
  ${app_dir}/gui/MainWindowSurfaces.cpp
  ${app_dir}/gui/MainWindowVolumes.cpp
  ${app_dir}/gui/PluginPanels.cpp
  ${app_dir}/gui/PluginPanelsRun.cpp
  ${app_dir}/gui/PluginPanelsScene.cpp
  ${app_dir}/gui/RenderDock.cpp
  ${app_dir}/gui/SceneDock.cpp
  ${app_dir}/gui/UndoCommands.cpp
  ${app_dir}/views/SliceView.h
  ${app_dir}/views/SliceViewPipeline.h
  ${app_dir}/views/SliceOverlay.h
  ${app_dir}/views/SurfaceView.h
  ${app_dir}/panels/DicomInfoPanel.h
  ${app_dir}/panels/GeometryReportPanel.h
  ${app_dir}/panels/MeasurementPanel.h
  ${app_dir}/panels/SurfacePanel.h
  ${app_dir}/gui/CsgEditor.h
  ${app_dir}/gui/MainWindow.h
  ${app_dir}/gui/MainWindowDetail.h
  ${app_dir}/gui/PluginPanels.h
  ${app_dir}/gui/PluginPanelsDetail.h
  ${app_dir}/gui/SceneDock.h
  ${app_dir}/gui/RenderDock.h)
set_target_properties(isolab_app_ui PROPERTIES AUTOMOC ON)
target_link_libraries(isolab_app_ui PUBLIC isolab_app_core isolab_app_vtk isolab::plugin_ui Qt5::Widgets ${isolab_app_vtk_modules}
  PRIVATE isolab_warnings)
vtk_module_autoinit(TARGETS isolab_app_ui MODULES ${isolab_app_vtk_modules})

add_executable(isolab ${app_dir}/gui/main.cpp)
target_link_libraries(isolab PRIVATE isolab_app_ui Qt5::Gui Qt5::Widgets isolab_warnings)
vtk_module_autoinit(TARGETS isolab MODULES ${isolab_app_vtk_modules})
# The plugin API libraries install beside the programs' lib folder (relocatable .tar.gz too).
set_target_properties(isolab PROPERTIES INSTALL_RPATH "$ORIGIN/../lib")
install(TARGETS isolab RUNTIME DESTINATION bin)
