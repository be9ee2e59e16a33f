# Install layout, desktop integration and packages: a Debian package (.deb) and a relocatable .tar.gz,
# both made by CPack from the project's install() rules (docs/packaging.md).
#
# Nothing here lists the programs or plugins: every install(TARGETS ...) rule anywhere in the project
# lands in the packages, so isolab-view and the plugins join by installing themselves:
#   programs  install(TARGETS isolab-view RUNTIME DESTINATION bin)          + packaging/man/<name>.1.in
#             (without a page, one is made from the program's --help with help2man at install time)
#   plugins   install(TARGETS <plugin> LIBRARY DESTINATION ${ISOLAB_INSTALL_PLUGINDIR})
# Everything without a COMPONENT is in the package isolab; headers, .so links, the static libgeom and
# the CMake package are COMPONENT dev, the package isolab-dev (plugins/api, "--- CPack" below).
# This folder is added last (top-level CMakeLists.txt), so its install(CODE) step runs after every
# other install rule and sees everything installed.

# ISOLAB_INSTALL_PLUGINDIR (lib/isolab/plugins) is set in cmake/IsolabHelpers.cmake, before the plugins.
set(gen ${CMAKE_CURRENT_BINARY_DIR})

# --- The release: version and date from the top entry of packaging/changelog (Debian format) -------
file(STRINGS changelog changelog_lines)
list(GET changelog_lines 0 changelog_head)
string(REGEX MATCH "^isolab \\(([^)]+)\\)" _ "${changelog_head}")
set(ISOLAB_CHANGELOG_VERSION "${CMAKE_MATCH_1}")
foreach(line IN LISTS changelog_lines)
  if(line MATCHES "^ -- .*  [A-Z][a-z][a-z], ([0-9][0-9]?) ([A-Z][a-z][a-z]) ([0-9][0-9][0-9][0-9]) ")
    set(day ${CMAKE_MATCH_1})
    set(month_name ${CMAKE_MATCH_2})
    set(year ${CMAKE_MATCH_3})
    break()
  endif()
endforeach()
if(NOT DEFINED year)
  message(FATAL_ERROR "packaging/changelog: no ' -- Name <mail>  Day, DD Mon YYYY HH:MM:SS +ZZZZ' line in the top entry")
endif()
set(months Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec)
list(FIND months "${month_name}" month)
if(month EQUAL -1)
  message(FATAL_ERROR "packaging/changelog: '${month_name}' is not a month (Jan ... Dec)")
endif()
math(EXPR month "${month} + 1")
if(month LESS 10)
  set(month "0${month}")
endif()
if(day LESS 10)
  set(day "0${day}")
endif()
set(ISOLAB_RELEASE_DATE "${year}-${month}-${day}")
if(NOT ISOLAB_CHANGELOG_VERSION STREQUAL PROJECT_VERSION)
  # Not fatal, so a version bump does not break everyone's build; the packaging test fails on it.
  message(WARNING "packaging/changelog's top entry is ${ISOLAB_CHANGELOG_VERSION} but the project is "
                  "${PROJECT_VERSION}: add a changelog entry for ${PROJECT_VERSION}")
endif()

# --- Generated data: metainfo, man pages, changelog.gz, PNG icons --------------------------------
configure_file(org.isolab.Isolab.metainfo.xml ${gen}/org.isolab.Isolab.metainfo.xml @ONLY)

# gzip -9n: no name or time stamp in the header, so the files (and the package) are reproducible.
find_program(ISOLAB_GZIP gzip REQUIRED)
set(generated "")
function(isolab_gzip_copy in out)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E copy ${in} ${out}.tmp
    COMMAND ${ISOLAB_GZIP} -9n -f ${out}.tmp
    COMMAND ${CMAKE_COMMAND} -E rename ${out}.tmp.gz ${out}
    DEPENDS ${in} VERBATIM)
endfunction()

# One page per program: packaging/man/<program>.1.in (troff, @PROJECT_VERSION@ and @ISOLAB_RELEASE_DATE@
# filled in). A new program adds its page there; the packaging test fails for a program without one.
# A page is installed only when its program is a target of this build (isolab-view may not be yet).
file(GLOB man_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/man/*.1.in)
set(man_pages "")
foreach(src IN LISTS man_sources)
  get_filename_component(page ${src} NAME_WLE)   # isolab-cli.1
  get_filename_component(program ${page} NAME_WLE)
  if(NOT TARGET ${program})
    continue()
  endif()
  configure_file(${src} ${gen}/man/${page} @ONLY)
  isolab_gzip_copy(${gen}/man/${page} ${gen}/man/${page}.gz)
  list(APPEND man_pages ${gen}/man/${page}.gz)
endforeach()
isolab_gzip_copy(${CMAKE_CURRENT_SOURCE_DIR}/changelog ${gen}/changelog.gz)

# PNG icons rendered from the SVG: librsvg's rsvg-convert (scripts/setup), else ImageMagick.
set(ISOLAB_ICON_SIZES 16 22 24 32 48 64 128 256)
set(icon_svg ${CMAKE_CURRENT_SOURCE_DIR}/icons/isolab.svg)
find_program(ISOLAB_RSVG_CONVERT rsvg-convert)
find_program(ISOLAB_IM_CONVERT convert)
set(icon_pngs "")
foreach(size IN LISTS ISOLAB_ICON_SIZES)
  set(png ${gen}/icons/${size}x${size}/isolab.png)
  if(ISOLAB_RSVG_CONVERT)
    set(render ${ISOLAB_RSVG_CONVERT} --width=${size} --height=${size} --output=${png} ${icon_svg})
  elseif(ISOLAB_IM_CONVERT)
    set(render ${ISOLAB_IM_CONVERT} -background none -density 300 ${icon_svg} -resize ${size}x${size} ${png})
  else()
    message(FATAL_ERROR "packaging: neither rsvg-convert (librsvg2-bin) nor ImageMagick's convert is installed; "
                        "run scripts/setup --packaging")
  endif()
  add_custom_command(OUTPUT ${png}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}/icons/${size}x${size}
    COMMAND ${render}
    DEPENDS ${icon_svg} VERBATIM)
  list(APPEND icon_pngs ${png})
endforeach()

add_custom_target(isolab_packaging_data ALL DEPENDS ${man_pages} ${gen}/changelog.gz ${icon_pngs})

# --- Install layout (prefix /usr in the .deb, the archive's own folder in the .tar.gz) ------------
install(FILES isolab.desktop DESTINATION share/applications)
install(FILES ${gen}/org.isolab.Isolab.metainfo.xml DESTINATION share/metainfo)
install(FILES isolab-mime.xml DESTINATION share/mime/packages RENAME isolab.xml)
install(FILES ${icon_svg} DESTINATION share/icons/hicolor/scalable/apps)
foreach(size IN LISTS ISOLAB_ICON_SIZES)
  install(FILES ${gen}/icons/${size}x${size}/isolab.png DESTINATION share/icons/hicolor/${size}x${size}/apps)
endforeach()
install(FILES ${man_pages} DESTINATION share/man/man1)
install(FILES copyright ${gen}/changelog.gz DESTINATION share/doc/isolab)
install(FILES copyright ${gen}/changelog.gz DESTINATION share/doc/isolab-dev COMPONENT dev)
# Tags lintian reports that are right for this package, each explained in packaging/lintian-notes.md.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/lintian-overrides)
  install(FILES lintian-overrides DESTINATION share/lintian/overrides RENAME isolab)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/lintian-overrides-dev)
  install(FILES lintian-overrides-dev DESTINATION share/lintian/overrides RENAME isolab-dev COMPONENT dev)
endif()
foreach(doc user-guide.md plugin-guide.md implicit-spec.md info-json.md csg-spec.md sweep-spec.md raytracer-scene.md)
  if(EXISTS ${PROJECT_SOURCE_DIR}/docs/${doc})
    install(FILES ${PROJECT_SOURCE_DIR}/docs/${doc} DESTINATION share/doc/isolab)
  endif()
endforeach()
file(GLOB screenshots CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/screenshots/*.png)
if(screenshots)
  install(FILES ${screenshots} DESTINATION share/doc/isolab/screenshots)
endif()

# --- find_package(Isolab) for plugins built out of tree -----------------------------------------
# The plugin API installs its headers and targets with EXPORT IsolabTargets (plugins/api/CMakeLists.txt);
# the config is written only once such a target exists, so the project configures before and after.
set(ISOLAB_EXPORTED_CANDIDATES isolab_plugin_api isolab_plugin_ui)
set(isolab_exported "")
foreach(t IN LISTS ISOLAB_EXPORTED_CANDIDATES)
  if(TARGET ${t})
    list(APPEND isolab_exported ${t})
  endif()
endforeach()
if(isolab_exported)
  # find_dependency() for every imported package in the exported targets' link interface, following
  # the project's own targets (isolab::geom -> OpenMeshCore, ...).
  set(deps "")
  set(seen "")
  set(pending ${isolab_exported})
  while(pending)
    list(POP_FRONT pending t)
    if(t IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${t})
    string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" t "${t}")
    if(TARGET ${t})
      get_target_property(aliased ${t} ALIASED_TARGET)
      get_target_property(imported ${t} IMPORTED)
      if(aliased)
        list(APPEND pending ${aliased})
        continue()
      elseif(NOT imported)
        get_target_property(links ${t} INTERFACE_LINK_LIBRARIES)
        if(links)
          list(APPEND pending ${links})
        endif()
        continue()
      endif()
    endif()
    if(t MATCHES "^Qt5::(.+)$")
      list(APPEND deps "find_dependency(Qt5 COMPONENTS ${CMAKE_MATCH_1})")
    elseif(t MATCHES "^OpenMesh")
      list(APPEND deps "find_dependency(OpenMesh)")
    elseif(t MATCHES "^TBB::")
      list(APPEND deps "find_dependency(TBB CONFIG)")  # the config, as the top level finds it
    elseif(t MATCHES "^OpenVDB::")
      # Debian's OpenVDB has a find module, not a config; TBB's config must come first (top level).
      find_file(openvdb_module FindOpenVDB.cmake PATHS ${CMAKE_MODULE_PATH} NO_DEFAULT_PATH)
      get_filename_component(openvdb_module_dir "${openvdb_module}" DIRECTORY)
      list(APPEND deps "find_dependency(TBB CONFIG)"
                       "list(APPEND CMAKE_MODULE_PATH \"${openvdb_module_dir}\")"
                       "find_dependency(OpenVDB)")
    elseif(t MATCHES "^([A-Za-z0-9_]+)::")
      set(package ${CMAKE_MATCH_1})
      if(NOT package MATCHES "^[Ii]solab$")
        list(APPEND deps "find_dependency(${package})")
      endif()
    endif()
  endwhile()
  list(REMOVE_DUPLICATES deps)
  list(JOIN deps "\n" ISOLAB_CONFIG_DEPENDENCIES)

  include(CMakePackageConfigHelpers)
  set(config_dir lib/cmake/Isolab)
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/IsolabConfig.cmake.in ${gen}/IsolabConfig.cmake
    INSTALL_DESTINATION ${config_dir}
    PATH_VARS ISOLAB_INSTALL_PLUGINDIR)
  write_basic_package_version_file(${gen}/IsolabConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
  install(EXPORT IsolabTargets NAMESPACE Isolab:: DESTINATION ${config_dir} FILE IsolabTargets.cmake COMPONENT dev)
  install(FILES ${gen}/IsolabConfig.cmake ${gen}/IsolabConfigVersion.cmake DESTINATION ${config_dir} COMPONENT dev)
endif()

# --- RPATH: installed programs and plugins find the project's shared libraries ----------------------
# Shared libraries of the project are private: lib/isolab (plugins/api), not on the loader's path, so
# programs and plugins that link them need $ORIGIN-relative RUNPATHs, in the .deb and the relocatable
# .tar.gz alike (lintian accepts $ORIGIN RUNPATHs into the package's own folder). A target that sets its own
# INSTALL_RPATH keeps it. The build-tree RPATH never reaches an installed file (CMake rewrites it).
function(isolab_collect_targets dir out)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub IN LISTS subdirs)
    isolab_collect_targets(${sub} more)
    list(APPEND targets ${more})
  endforeach()
  set(${out} ${targets} PARENT_SCOPE)
endfunction()
isolab_collect_targets(${PROJECT_SOURCE_DIR} all_targets)
set(project_shared "")
foreach(t IN LISTS all_targets)
  get_target_property(type ${t} TYPE)
  if(type STREQUAL "SHARED_LIBRARY")
    list(APPEND project_shared ${t})
  endif()
endforeach()
if(project_shared)
  foreach(t IN LISTS all_targets)
    get_target_property(type ${t} TYPE)
    get_target_property(rpath ${t} INSTALL_RPATH)
    if(NOT type MATCHES "^(EXECUTABLE|MODULE_LIBRARY)$")
      continue()
    endif()
    if(rpath)
      # Programs written when the libraries were in lib/ say $ORIGIN/../lib: point that at lib/isolab.
      if(type STREQUAL "EXECUTABLE" AND "$ORIGIN/../lib" IN_LIST rpath)
        list(TRANSFORM rpath REPLACE "^\\$ORIGIN/\\.\\./lib$" "$ORIGIN/../lib/isolab")
        set_target_properties(${t} PROPERTIES INSTALL_RPATH "${rpath}")
      endif()
      continue()
    endif()
    _isolab_link_closure(${t} closure)   # cmake/IsolabHelpers.cmake
    set(needs_rpath OFF)
    foreach(l IN LISTS project_shared)
      if(l IN_LIST closure)
        set(needs_rpath ON)
      endif()
    endforeach()
    if(NOT needs_rpath)
      continue()
    endif()
    if(type STREQUAL "EXECUTABLE")
      set_target_properties(${t} PROPERTIES INSTALL_RPATH "$ORIGIN/../lib/isolab")
    else()
      # plugins in lib/isolab/plugins
      set_target_properties(${t} PROPERTIES INSTALL_RPATH "$ORIGIN/..")
    endif()
  endforeach()
endif()

# --- Last install step: on everything installed ---------------------------------------------------
# Stripped installs (CPack: CPACK_STRIP_FILES) also lose the .comment and .note sections, as Debian's
# dh_strip does. Every program in bin/ needs a man page (Debian policy 12.1); say which one is missing.
find_program(ISOLAB_HELP2MAN help2man)
install(CODE "set(_isolab_strip \"${CMAKE_STRIP}\")
  set(_isolab_help2man \"${ISOLAB_HELP2MAN}\")
  set(_isolab_gzip \"${ISOLAB_GZIP}\")
  set(_isolab_version \"${PROJECT_VERSION}\")")
install(CODE [[
  set(_root "$ENV{DESTDIR}${CMAKE_INSTALL_PREFIX}")
  if(CMAKE_INSTALL_DO_STRIP AND _isolab_strip)
    file(GLOB_RECURSE _files LIST_DIRECTORIES false "${_root}/bin/*" "${_root}/lib/isolab/*")
    foreach(_f IN LISTS _files)
      if(NOT IS_SYMLINK "${_f}")
        file(READ "${_f}" _magic LIMIT 4 HEX)
        if(_magic STREQUAL "7f454c46")
          execute_process(COMMAND "${_isolab_strip}" --remove-section=.comment --remove-section=.note "${_f}"
                          RESULT_VARIABLE _rc)
          if(NOT _rc EQUAL 0)
            message(FATAL_ERROR "packaging: ${_isolab_strip} failed on ${_f}")
          endif()
        endif()
      endif()
    endforeach()
  endif()
  file(GLOB _programs LIST_DIRECTORIES false "${_root}/bin/*")
  foreach(_p IN LISTS _programs)
    get_filename_component(_name "${_p}" NAME)
    set(_page "${_root}/share/man/man1/${_name}.1.gz")
    if(NOT EXISTS "${_page}" AND _isolab_help2man)
      # No packaging/man/<name>.1.in yet: a stop-gap page from the program's --help (and --version),
      # made without a display. help2man dates it with the build's month (or SOURCE_DATE_EPOCH's).
      file(MAKE_DIRECTORY "${_root}/share/man/man1")
      execute_process(COMMAND ${CMAKE_COMMAND} -E env QT_QPA_PLATFORM=offscreen
                        "${_isolab_help2man}" --no-info --no-discard-stderr --section=1
                        "--version-string=${_isolab_version}" "--name=part of Isolab" "--output=${_root}/share/man/man1/${_name}.1" "${_p}"
                      RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_QUIET TIMEOUT 30)
      if(_rc EQUAL 0)
        execute_process(COMMAND "${_isolab_gzip}" -9n -f "${_root}/share/man/man1/${_name}.1" RESULT_VARIABLE _rc)
      endif()
      if(_rc EQUAL 0)
        message(STATUS "packaging: ${_name}.1.gz made from '${_name} --help' (help2man); add packaging/man/${_name}.1.in")
      else()
        file(REMOVE "${_root}/share/man/man1/${_name}.1")
      endif()
    endif()
    if(NOT EXISTS "${_page}")
      message(WARNING "packaging: ${_name} is installed without a man page; add packaging/man/${_name}.1.in")
    endif()
  endforeach()
]])

# The same for the component dev (isolab-dev): its static libraries as dh_strip treats them, debug
# symbols, .comment and .note out, deterministic archive headers.
install(CODE "set(_isolab_strip \"${CMAKE_STRIP}\")" COMPONENT dev)
install(CODE [[
  file(GLOB _archives LIST_DIRECTORIES false "$ENV{DESTDIR}${CMAKE_INSTALL_PREFIX}/lib/isolab/*.a")
  if(CMAKE_INSTALL_DO_STRIP AND _isolab_strip)
    foreach(_a IN LISTS _archives)
      execute_process(COMMAND "${_isolab_strip}" --strip-debug --remove-section=.comment --remove-section=.note
                              --enable-deterministic-archives "${_a}" RESULT_VARIABLE _rc)
      if(NOT _rc EQUAL 0)
        message(FATAL_ERROR "packaging: ${_isolab_strip} failed on ${_a}")
      endif()
    endforeach()
  endif()
]] COMPONENT dev)

# --- CPack ---------------------------------------------------------------------------------------
set(CPACK_GENERATOR "DEB;TGZ")
set(CPACK_PACKAGE_NAME isolab)
include(DebianPackage.cmake)  # vendor, maintainer, Debian file name, section, xz, shlibdeps, stripping
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "medical volume viewer with exact patient geometry")
set(CPACK_PACKAGE_DESCRIPTION
"Isolab opens CT and MR volumes (DICOM series, NIfTI, NRRD, MetaImage),
keeps their patient geometry exact (anisotropic spacing, gantry tilt,
uneven slice positions), shows them as axial, coronal and sagittal slices
in true proportions and extracts isosurfaces in patient millimetres.

The package holds the Qt/VTK application isolab, the headless command
line isolab-cli (geometry reports, isosurfaces, slices; JSON output),
isolab-synth (phantoms with analytic truth) and the plugins shipped with
Isolab.")
set(CPACK_PACKAGE_FILE_NAME "isolab-${PROJECT_VERSION}-linux-${CMAKE_SYSTEM_PROCESSOR}")

# Depends (dpkg-shlibdeps, DebianPackage.cmake): the run-time pieces that are not linked come with the
# linked libraries: Qt's xcb platform plugin is in libqt5gui5; libGL.so.1 (libgl1) pulls
# libglx-mesa0 and with it libgl1-mesa-dri, Mesa's llvmpipe software renderer; libqt5gui5 pulls
# fontconfig and a font. So nothing is added by hand (docs/packaging.md, "Dependencies").
# Only for `isolab PATH --screenshot OUT.png` on machines without a display (xvfb-run).
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "xvfb, xauth")

# Two Debian packages from the install components (docs/packaging.md):
#   isolab      every install() rule without a COMPONENT (programs, plugins, private runtime libraries
#               in /usr/lib/isolab, desktop files, docs), so new programs and plugins land there
#   isolab-dev  COMPONENT dev: headers, .so links, libisolab_geom.a, lib/cmake/Isolab (plugins/api)
# The .tar.gz stays one archive with both (CPACK_ARCHIVE_COMPONENT_INSTALL is off).
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL Unspecified)
if(isolab_exported)
  list(APPEND CPACK_COMPONENTS_ALL dev)
endif()
set(CPACK_DEBIAN_UNSPECIFIED_PACKAGE_NAME isolab)
set(CPACK_DEBIAN_UNSPECIFIED_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_DEV_PACKAGE_NAME isolab-dev)
set(CPACK_DEBIAN_DEV_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEV_PACKAGE_SHLIBDEPS OFF)   # headers, a static library and CMake files: no ELF to scan
set(CPACK_DEBIAN_DEV_PACKAGE_SUGGESTS "")
# What the exported targets need at build time (IsolabConfig.cmake's find_dependency calls): the -dev
# packages of the libraries in their link interface, and the runtime package of this very version.
set(dev_depends "isolab (= ${PROJECT_VERSION})")
foreach(dep IN LISTS deps)
  if(dep MATCHES "find_dependency\\(nlohmann_json")
    list(APPEND dev_depends nlohmann-json3-dev)
  elseif(dep MATCHES "find_dependency\\(OpenMesh")
    list(APPEND dev_depends libopenmesh-dev)
  elseif(dep MATCHES "find_dependency\\(Qt5")
    list(APPEND dev_depends qtbase5-dev)
  elseif(dep MATCHES "find_dependency\\(TBB")
    list(APPEND dev_depends libtbb-dev)
  elseif(dep MATCHES "find_dependency\\(OpenVDB")
    list(APPEND dev_depends libopenvdb-dev)
  elseif(dep MATCHES "find_dependency\\(PNG")
    list(APPEND dev_depends libpng-dev)
  elseif(dep MATCHES "find_dependency\\(([A-Za-z0-9_]+)")
    message(WARNING "packaging: no Debian -dev package known for find_dependency(${CMAKE_MATCH_1}); "
                    "add it to isolab-dev's Depends in packaging/CMakeLists.txt")
  endif()
endforeach()
list(REMOVE_DUPLICATES dev_depends)
list(JOIN dev_depends ", " CPACK_DEBIAN_DEV_PACKAGE_DEPENDS)
# Each package's Description: its own synopsis line, then the text. CPackDeb would put
# CPACK_PACKAGE_DESCRIPTION_SUMMARY in front of both, so that is emptied here (after its last use).
set(CPACK_DEBIAN_UNSPECIFIED_DESCRIPTION "${CPACK_PACKAGE_DESCRIPTION_SUMMARY}\n${CPACK_PACKAGE_DESCRIPTION}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "")
set(CPACK_DEBIAN_DEV_DESCRIPTION "plugin SDK for Isolab, the medical volume viewer
Isolab opens CT and MR volumes (DICOM series, NIfTI, NRRD, MetaImage),
keeps their patient geometry exact and extracts isosurfaces in patient
millimetres.

This package holds what is needed to build Isolab plugins out of tree:
the headers of the plugin API and of libgeom, the link libraries and the
CMake package (find_package(Isolab)).")

include(CPack)
