# bench_dvr: frames per second of Isolab's 3-D view (SurfaceView, its VolumeRendering) rendering a
# 512 x 512 x 400 int16 CT (data-synth's ct-torso) with the CT-bone preset, against the same
# vtkSmartVolumeMapper driven by plain VTK in the same run, under Xvfb/Mesa. Not a test.
if(TARGET isolab_app_ui)
  add_executable(bench_dvr main.cpp)
  target_link_libraries(bench_dvr PRIVATE isolab_app_ui isolab::synth Qt5::Widgets VTK::RenderingCore VTK::RenderingOpenGL2
    VTK::RenderingVolume VTK::RenderingVolumeOpenGL2 VTK::GUISupportQt VTK::InteractionStyle isolab_warnings)
  vtk_module_autoinit(TARGETS bench_dvr MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::InteractionStyle
    VTK::RenderingFreeType)
endif()
