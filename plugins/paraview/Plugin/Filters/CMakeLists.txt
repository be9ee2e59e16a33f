# The filters: VTK 9.2 (ParaView's) on the outside, Isolab's cores inside.
vtk_module_add_module(Isolab::ParaViewFilters
  CLASSES vtkIsolabVolumeReader vtkIsolabIsosurface vtkIsolabMergePieces vtkIsolabMeshReport
  SOURCES IsolabVtkConvert.cxx
  PRIVATE_HEADERS IsolabVtkConvert.h)
vtk_module_link(Isolab::ParaViewFilters PRIVATE isolab_cores)
# Every Isolab function it calls must be in libisolab_cores.so (cores/IsolabCores.cpp lists them):
# a missing one fails here, at link time, not when ParaView loads the plugin.
vtk_module_link_options(Isolab::ParaViewFilters PRIVATE "LINKER:--no-undefined")
