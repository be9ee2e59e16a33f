# isolab: the Qt 5 + VTK 9 desktop application.
# The layers are libraries so that tests link them without the window:
#   isolab_app_core  core/    the document and its scene, sessions, background jobs, display defaults; Qt Core, no VTK
#   isolab_app_vtk   vtk/     TriangleMesh -> vtkPolyData, SliceImage -> vtkImageData
#   isolab_app_ui    views/ (VTK widgets), docks/ (dock contents), window/ (MainWindow, undo commands)
# Includes are relative to this folder: "core/Document.h", "docks/PluginPanels.h", "window/MainWindow.h".

set(isolab_app_vtk_modules
  VTK::CommonCore VTK::CommonDataModel VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingAnnotation
  VTK::RenderingFreeType VTK::InteractionStyle VTK::InteractionWidgets VTK::GUISupportQt
  VTK::RenderingVolume VTK::RenderingVolumeOpenGL2)

add_library(isolab_app_core STATIC
  core/BackgroundJob.cpp
  core/CommandLine.cpp
  core/DisplayDefaults.cpp
  core/Document.cpp
  core/PatientInfo.cpp
  core/SceneDocument.cpp
  core/LabelMapDocument.cpp
  core/SliceNavigation.cpp
  core/Session.cpp
  core/Settings.cpp
  core/SplineEditing.cpp
  core/SurfaceSource.cpp
  core/ViewerState.cpp
  core/VolumeRenderingSettings.cpp
  core/BackgroundJob.h
  core/Document.h)
set_target_properties(isolab_app_core PROPERTIES AUTOMOC ON)
target_include_directories(isolab_app_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isolab_app_core PUBLIC isolab::volume isolab::plugin_api Qt5::Core Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json isolab_warnings)
target_compile_definitions(isolab_app_core PRIVATE ISOLAB_VERSION="${PROJECT_VERSION}")

add_library(isolab_app_vtk STATIC vtk/VtkAdaptors.cpp vtk/VtkVolumeAdaptor.cpp)
target_include_directories(isolab_app_vtk PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isolab_app_vtk PUBLIC isolab::volume VTK::CommonCore VTK::CommonDataModel PRIVATE isolab_warnings)

add_library(isolab_app_ui STATIC
  views/SliceView.cpp
  views/SliceViewInteraction.cpp
  views/SliceViewOverlays.cpp
  views/SliceOverlay.cpp
  views/SliceLabels.cpp
  views/OrientationMarker.cpp
  views/SurfaceView.cpp
  views/VolumeRendering.cpp
  docks/TransferFunctionEditor.cpp
  docks/VolumeRenderingDock.cpp
  docks/SegmentEditor.cpp
  docks/SegmentEditorTools.cpp
  docks/DicomInfoPanel.cpp
  docks/PacsDialog.cpp
  docks/GeometryReportPanel.cpp
  docks/MeasurementPanel.cpp
  docks/SurfacePanel.cpp
  docks/CsgEditor.cpp
  docks/SplineEditor.cpp
  docks/SubdivisionEditor.cpp
  docks/TimelineDock.cpp
  docks/CurveEditor.cpp
  docks/PoseEditor.cpp
  window/MainWindow.cpp
  window/MainWindowFiles.cpp
  window/MainWindowLayout.cpp
  window/MainWindowScreenshots.cpp
  window/MainWindowSurfaces.cpp
  window/MainWindowVolumes.cpp
  docks/PluginPanels.cpp
  docks/PluginPanelsRun.cpp
  docks/PluginPanelsScene.cpp
  docks/RenderDock.cpp
  docks/SceneDock.cpp
  docks/AnimationExport.cpp
  window/UndoCommands.cpp
  views/SliceView.h
  views/SliceViewPipeline.h
  views/SliceOverlay.h
  views/SliceLabels.h
  views/SurfaceView.h
  views/VolumeRendering.h
  docks/TransferFunctionEditor.h
  docks/VolumeRenderingDock.h
  docks/DicomInfoPanel.h
  docks/GeometryReportPanel.h
  docks/MeasurementPanel.h
  docks/SurfacePanel.h
  docks/CsgEditor.h
  window/MainWindow.h
  window/MainWindowDetail.h
  docks/PluginPanels.h
  docks/PluginPanelsDetail.h
  docks/SceneDock.h
  docks/RenderDock.h
  docks/AnimationExport.h)
set_target_properties(isolab_app_ui PROPERTIES AUTOMOC ON)
target_link_libraries(isolab_app_ui PUBLIC isolab_app_core isolab_app_vtk isolab::plugin_ui Qt5::Widgets ${isolab_app_vtk_modules}
  PRIVATE isolab::builtin isolab::plugin_shared_ui isolab_warnings)  # the built-in algorithms and their generated panels
vtk_module_autoinit(TARGETS isolab_app_ui MODULES ${isolab_app_vtk_modules})

add_executable(isolab window/main.cpp)
target_link_libraries(isolab PRIVATE isolab_app_ui Qt5::Gui Qt5::Widgets isolab_warnings)
vtk_module_autoinit(TARGETS isolab MODULES ${isolab_app_vtk_modules})
# The plugin API libraries install beside the programs' lib folder (relocatable .tar.gz too).
set_target_properties(isolab PROPERTIES INSTALL_RPATH "$ORIGIN/../lib")
install(TARGETS isolab RUNTIME DESTINATION bin)
