# The package builds (cpack) and holds what it should: control data, file list, no RPATH into the build
# tree, man pages matching --help, valid desktop/AppStream/MIME files. CTest label "packaging", well
# under two minutes. Needs dpkg-deb and dpkg-shlibdeps (Debian's dpkg-dev, in build-essential).
find_program(ISOLAB_DPKG_DEB dpkg-deb)
find_program(ISOLAB_DPKG_SHLIBDEPS dpkg-shlibdeps)
if(NOT ISOLAB_DPKG_DEB OR NOT ISOLAB_DPKG_SHLIBDEPS)
  message(STATUS "tests/packaging: dpkg-deb or dpkg-shlibdeps not found (dpkg-dev); packaging test not registered")
  return()
endif()

set(programs isolab-cli isolab-synth)
if(ISOLAB_BUILD_APP)
  list(APPEND programs isolab)
endif()
add_test(NAME "packaging: deb metadata, file list, RPATH and man pages"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check-package ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${PROJECT_VERSION} ${programs})
# cpack installs into the build folder's _CPack_Packages: one at a time. About a minute on an idle 2-core machine,
# several under a parallel test run (lintian, dpkg-shlibdeps): a generous limit.
set_tests_properties("packaging: deb metadata, file list, RPATH and man pages" PROPERTIES
  LABELS packaging TIMEOUT 400 RESOURCE_LOCK isolab_cpack)

# The plugin developer guide is true: plugins/example builds out of tree against a temporary install
# of this build (find_package(Isolab), the CMakeLists.txt from docs/plugin-guide.md section 5), and
# the installed isolab-cli loads it and runs its verb. About a minute with -j1.
if(TARGET isolab_plugin_api)
  add_test(NAME "packaging: plugin SDK, plugins/example out of tree against the installed Isolab"
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check-plugin-sdk ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties("packaging: plugin SDK, plugins/example out of tree against the installed Isolab" PROPERTIES
    LABELS packaging TIMEOUT 300)
endif()
