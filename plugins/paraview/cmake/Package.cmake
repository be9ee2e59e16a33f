# The optional Debian package isolab-paraview (scripts/package builds it after the isolab packages;
# docs/packaging.md): the plugin, its filter module and the private libisolab_cores.so in
# /usr/lib/isolab/paraview/IsolabParaView, Depends from dpkg-shlibdeps (ParaView 5.11's libraries, the
# paraview package of this very version, ITK, OpenVDB, DCMTK...). python3-paraview is recommended: pvpython and pvbatch scripts need it (on a
# machine without python3-vtk9, it installs; packaging/test-install loads the plugin with it).
install(FILES "${ISOLAB_BUILD_DIR}/lib/paraview/libisolab_cores.so" DESTINATION "${ISOLAB_PARAVIEW_PLUGIN_DIR}"
  PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ)
# CPACK_STRIP_FILES strips the project's own targets only; the cores come as a file.
install(CODE "execute_process(COMMAND \"${CMAKE_STRIP}\" --strip-unneeded --remove-section=.comment --remove-section=.note
  \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${ISOLAB_PARAVIEW_PLUGIN_DIR}/libisolab_cores.so\" COMMAND_ERROR_IS_FATAL ANY)")
set(ISOLAB_PACKAGING_DIR "${ISOLAB_SOURCE_DIR}/packaging")
find_program(ISOLAB_GZIP gzip REQUIRED)
add_custom_command(OUTPUT "${CMAKE_BINARY_DIR}/changelog.gz"
  COMMAND "${ISOLAB_GZIP}" -9n -c "${ISOLAB_PACKAGING_DIR}/changelog" > "${CMAKE_BINARY_DIR}/changelog.gz"
  DEPENDS "${ISOLAB_PACKAGING_DIR}/changelog" VERBATIM)
add_custom_target(isolab_paraview_changelog ALL DEPENDS "${CMAKE_BINARY_DIR}/changelog.gz")
install(FILES "${ISOLAB_PACKAGING_DIR}/copyright" "${CMAKE_BINARY_DIR}/changelog.gz" DESTINATION share/doc/isolab-paraview)
install(FILES "${ISOLAB_PACKAGING_DIR}/lintian-overrides-paraview" DESTINATION share/lintian/overrides RENAME isolab-paraview)

set(ISOLAB_VERSION "${PROJECT_VERSION}" CACHE STRING "Isolab's version (the main tree's), the package's")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME isolab-paraview)
include("${ISOLAB_PACKAGING_DIR}/DebianPackage.cmake")  # as the isolab packages: maintainer, section, shlibdeps...
set(CPACK_PACKAGE_VERSION "${ISOLAB_VERSION}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "Isolab filters for ParaView
The Isolab plugin for ParaView 5.11: Isolab's geometry-faithful DICOM,
NIfTI, NRRD and MetaImage reader (spacing, origin and direction as read,
in LPS millimetres), its MC33 isosurface extracted piece by piece under
MPI (pvbatch, pvserver) with pieces that meet exactly, the merge of the
pieces into the one-process mesh and the mesh report (watertight,
manifold, area, volume) as a table.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS "${CMAKE_BINARY_DIR}/${ISOLAB_PARAVIEW_PLUGIN_DIR}" "${ISOLAB_BUILD_DIR}/lib/paraview")
# The run-time components only: not the filter module's client-server wrapping archive ("development").
set(CPACK_INSTALL_CMAKE_PROJECTS "${CMAKE_BINARY_DIR};IsolabParaView;runtime;/" "${CMAKE_BINARY_DIR};IsolabParaView;Unspecified;/")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3-paraview")
include(CPack)
