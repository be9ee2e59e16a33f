# Shared CMake helpers for Isolab targets.

# Warnings for every Isolab target, without touching global flags.
add_library(isolab_warnings INTERFACE)
target_compile_options(isolab_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Wunused -Woverloaded-virtual
  -Wimplicit-fallthrough)

# isolab_library(NAME ALIAS SOURCES ...): a static library with include/ as its public headers.
function(isolab_library name alias)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_LINKS;PRIVATE_LINKS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  add_library(${alias} ALIAS ${name})
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_LINKS} PRIVATE isolab_warnings ${ARG_PRIVATE_LINKS})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# Collects the link closure of a target (names as written in target_link_libraries).
function(_isolab_link_closure target out)
  set(seen "")
  set(pending ${target})
  while(pending)
    list(POP_FRONT pending t)
    if(t IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${t})
    if(TARGET ${t})
      get_target_property(aliased ${t} ALIASED_TARGET)
      if(aliased)
        list(APPEND pending ${aliased})
      endif()
      get_target_property(type ${t} TYPE)
      set(props INTERFACE_LINK_LIBRARIES)
      if(NOT type STREQUAL "INTERFACE_LIBRARY")
        list(APPEND props LINK_LIBRARIES)
      endif()
      foreach(p ${props})
        get_target_property(libs ${t} ${p})
        if(libs)
          foreach(l ${libs})
            string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" l "${l}")
            list(APPEND pending ${l})
          endforeach()
        endif()
      endforeach()
    endif()
  endwhile()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()

# Fails the configure step when one of the given targets links Qt or VTK, directly or not.
function(isolab_forbid_gui_links)
  foreach(t ${ARGN})
    _isolab_link_closure(${t} closure)
    foreach(l ${closure})
      if(l MATCHES "^(Qt5?::|VTK::|vtk)" OR l MATCHES "libQt5|libvtk")
        message(FATAL_ERROR "Layering: ${t} links ${l}; libgeom, libvolume and data-synth must not use Qt or VTK (DESIGN.md, Boundaries)")
      endif()
    endforeach()
  endforeach()
endfunction()

# Where plugins install, relative to the prefix (packaging/CMakeLists.txt, docs/packaging.md). Set here,
# before any plugin is declared.
set(ISOLAB_INSTALL_PLUGINDIR lib/isolab/plugins CACHE STRING "Plugin folder, relative to the install prefix")

# isolab_add_plugin(NAME SOURCES ... [LINKS ...] [UI_SOURCES ...] [UI_LINKS ...]
#                   [OUTPUT_DIRECTORY dir] [NO_INSTALL])
# A plugin: a MODULE library <NAME>.so in <build>/lib/isolab/plugins (installed to
# lib/isolab/plugins) from Qt-free SOURCES, linked to isolab::plugin_api; the configure step fails if
# it links Qt or VTK. With UI_SOURCES and the application built, its Qt panels are a second module
# <NAME>.ui.so beside it (linked to isolab::plugin_ui), loaded only by the application.
# OUTPUT_DIRECTORY and NO_INSTALL are for test plugins.
function(isolab_add_plugin name)
  cmake_parse_arguments(ARG "NO_INSTALL" "OUTPUT_DIRECTORY" "SOURCES;LINKS;UI_SOURCES;UI_LINKS" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "isolab_add_plugin(${name}): SOURCES are required")
  endif()
  if(NOT ARG_OUTPUT_DIRECTORY)
    set(ARG_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/isolab/plugins)
  endif()
  set(target isolab_plugin_${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE isolab::plugin_api isolab_warnings ${ARG_LINKS})
  # Hidden by default: only the entry point (ISOLAB_PLUGIN) is exported, so plugins cannot clash.
  set_target_properties(${target} PROPERTIES
    PREFIX "" OUTPUT_NAME ${name}
    LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIRECTORY}
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
    INSTALL_RPATH "$ORIGIN/..")  # lib/isolab/plugins -> lib/isolab (libisolab_plugin_api.so.1)
  isolab_forbid_gui_links(${target})
  if(NOT ARG_NO_INSTALL)
    install(TARGETS ${target} LIBRARY DESTINATION ${ISOLAB_INSTALL_PLUGINDIR})
  endif()
  if(ARG_UI_SOURCES AND TARGET isolab_plugin_ui)
    add_library(${target}_ui MODULE ${ARG_UI_SOURCES})
    target_link_libraries(${target}_ui PRIVATE isolab::plugin_ui isolab_warnings ${ARG_UI_LINKS})
    set_target_properties(${target}_ui PROPERTIES
      PREFIX "" OUTPUT_NAME ${name}.ui
      LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIRECTORY}
      AUTOMOC ON
      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
      INSTALL_RPATH "$ORIGIN/..")  # lib/isolab/plugins -> lib/isolab (libisolab_plugin_api.so.1)
    if(NOT ARG_NO_INSTALL)
      install(TARGETS ${target}_ui LIBRARY DESTINATION ${ISOLAB_INSTALL_PLUGINDIR})
    endif()
  endif()
endfunction()
