paraview_add_plugin(IsolabParaView
  VERSION "${PROJECT_VERSION}"
  MODULES Isolab::ParaViewFilters
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Filters/vtk.module"
  SERVER_MANAGER_XML "${CMAKE_CURRENT_SOURCE_DIR}/Filters/IsolabFilters.xml")
