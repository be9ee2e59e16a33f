# Debian 12's ParaView 5.11 CMake package (paraview-dev) imports the Python modules of
# python3-paraview, which conflicts with python3-vtk9 (libvtk9-dev's, so the main tree's) and is never
# installed here: find_package(ParaView) then fails on a missing vtkmodules/*.so. With
# ISOLAB_PYTHON3_PARAVIEW_ROOT (python3-paraview unpacked by `dpkg-deb -x`, scripts/build does it) the
# package folder is copied into the build folder and its imported Python files pointed at the
# unpacked tree; every other path stays the installed one (/usr). Sets ParaView_DIR.
set(_pv_installed /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/paraview-5.11)
if(NOT ISOLAB_PYTHON3_PARAVIEW_ROOT)
  return()  # an installed python3-paraview (the package test's bare Debian): the package as it is
endif()
set(_pv_python "${ISOLAB_PYTHON3_PARAVIEW_ROOT}/usr/lib/python3/dist-packages")
if(NOT EXISTS "${_pv_python}/paraview/simple.py" OR NOT EXISTS "${_pv_installed}/paraview-config.cmake")
  message(FATAL_ERROR "ParaView: need paraview-dev installed (${_pv_installed}) and python3-paraview unpacked in "
    "ISOLAB_PYTHON3_PARAVIEW_ROOT=${ISOLAB_PYTHON3_PARAVIEW_ROOT} (apt-get download python3-paraview; dpkg-deb -x ...)")
endif()
set(_pv_copy "${CMAKE_BINARY_DIR}/paraview-cmake/paraview-5.11")
file(GLOB_RECURSE _pv_files RELATIVE "${_pv_installed}" "${_pv_installed}/*.cmake")
foreach(f IN LISTS _pv_files)
  file(READ "${_pv_installed}/${f}" text)
  # Targets files find their prefix from where they lie: keep it the installed one ...
  string(REPLACE "get_filename_component(_IMPORT_PREFIX \"\${CMAKE_CURRENT_LIST_FILE}\" PATH)"
                 "get_filename_component(_IMPORT_PREFIX \"${_pv_installed}/${f}\" PATH)" text "${text}")
  get_filename_component(dir "${_pv_installed}/${f}" DIRECTORY)
  string(REPLACE "set(_vtk_module_import_prefix \"\${CMAKE_CURRENT_LIST_DIR}\")"
                 "set(_vtk_module_import_prefix \"${dir}\")" text "${text}")  # module properties
  string(REPLACE "get_filename_component(PACKAGE_PREFIX_DIR \"\${CMAKE_CURRENT_LIST_DIR}/"
                 "get_filename_component(PACKAGE_PREFIX_DIR \"${dir}/" text "${text}")  # VTK-m's config
  # ... except for python3-paraview's files, in the unpacked tree.
  string(REPLACE "\${_IMPORT_PREFIX}/lib/python3/dist-packages" "${_pv_python}" text "${text}")
  string(REPLACE "\${_vtk_module_import_prefix}/lib/${CMAKE_LIBRARY_ARCHITECTURE}/vtk/hierarchy"
                 "${ISOLAB_PYTHON3_PARAVIEW_ROOT}/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/vtk/hierarchy" text "${text}")  # wrapping hierarchies
  string(REPLACE "\${_IMPORT_PREFIX}/bin/pvpython" "${ISOLAB_PYTHON3_PARAVIEW_ROOT}/usr/bin/pvpython" text "${text}")
  file(WRITE "${_pv_copy}/${f}.new" "${text}")
  file(COPY_FILE "${_pv_copy}/${f}.new" "${_pv_copy}/${f}" ONLY_IF_DIFFERENT)
  file(REMOVE "${_pv_copy}/${f}.new")
endforeach()
# Non-CMake files of the package folder (e.g. templates) as they are.
file(GLOB_RECURSE _pv_other RELATIVE "${_pv_installed}" "${_pv_installed}/*")
list(REMOVE_ITEM _pv_other ${_pv_files})
foreach(f IN LISTS _pv_other)
  get_filename_component(d "${f}" DIRECTORY)
  file(COPY "${_pv_installed}/${f}" DESTINATION "${_pv_copy}/${d}")
endforeach()
set(ParaView_DIR "${_pv_copy}" CACHE PATH "ParaView's CMake package (a copy pointing at the unpacked python3-paraview)" FORCE)
