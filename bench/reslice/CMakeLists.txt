# bench_reslice: Isolab's SliceReslicer (axial and oblique 512 x 512 slices, trilinear) against
# VTK's vtkImageReslice on the same int16 volume, in one run.
add_executable(bench_reslice main.cpp)
target_link_libraries(bench_reslice PRIVATE isolab::volume VTK::CommonCore VTK::CommonDataModel VTK::CommonMath
  VTK::ImagingCore isolab_warnings)
