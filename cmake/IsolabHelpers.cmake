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

# Folders under plugins/ that any plugin may use: the API, its Qt side and the shared libraries.
set(ISOLAB_PLUGIN_COMMON_FOLDERS api panels shared)

# Fails the configure step when a plugin target compiles a source, or searches an include folder,
# inside another plugin's folder (plugins share code through plugins/shared, never each other's
# sources), or when one of its sources includes a header by a path that climbs out of its folder
# ("../"). Called deferred, at the end of the plugin's CMakeLists.txt, so include folders added
# after isolab_add_plugin are seen too.
function(_isolab_check_plugin_sources target plugin_dir)
  if(NOT TARGET ${target})
    return()
  endif()
  cmake_path(SET plugins_root NORMALIZE "${PROJECT_SOURCE_DIR}/plugins/")
  cmake_path(SET own NORMALIZE "${plugin_dir}/")
  get_target_property(sources ${target} SOURCES)
  get_target_property(includes ${target} INCLUDE_DIRECTORIES)
  if(NOT includes)
    set(includes "")
  endif()
  foreach(kind source include)
    if(kind STREQUAL "source")
      set(paths ${sources})
    else()
      set(paths ${includes})
    endif()
    foreach(p ${paths})
      string(REGEX REPLACE "^\\$<BUILD_INTERFACE:(.*)>$" "\\1" p "${p}")
      if(p MATCHES "^\\$<")
        continue()
      endif()
      cmake_path(ABSOLUTE_PATH p BASE_DIRECTORY "${plugin_dir}" NORMALIZE OUTPUT_VARIABLE abs)
      if(kind STREQUAL "include")
        string(APPEND abs "/")
      endif()
      cmake_path(IS_PREFIX plugins_root "${abs}" NORMALIZE under_plugins)
      cmake_path(IS_PREFIX own "${abs}" NORMALIZE under_own)
      if(NOT under_plugins OR under_own)
        continue()
      endif()
      file(RELATIVE_PATH rel "${plugins_root}" "${abs}")
      string(REGEX MATCH "^[^/]+" folder "${rel}")
      if(NOT folder IN_LIST ISOLAB_PLUGIN_COMMON_FOLDERS)
        message(FATAL_ERROR "Layering: ${target} uses the ${kind} plugins/${rel}, inside another plugin's folder; "
          "move shared code to plugins/shared and link isolab::plugin_shared (docs/architecture.md, Layering)")
      endif()
    endforeach()
  endforeach()
  foreach(s ${sources})
    cmake_path(ABSOLUTE_PATH s BASE_DIRECTORY "${plugin_dir}" NORMALIZE OUTPUT_VARIABLE abs)
    if(EXISTS "${abs}" AND NOT IS_DIRECTORY "${abs}")
      file(STRINGS "${abs}" climbing REGEX "^[ \t]*#[ \t]*include[ \t]*\"\\.\\./")
      if(climbing)
        list(GET climbing 0 first)
        message(FATAL_ERROR "Layering: ${abs} includes by a path out of its folder (${first}); plugins share headers through plugins/shared")
      endif()
    endif()
  endforeach()
endfunction()

# isolab_add_plugin(NAME SOURCES ... [LINKS ...] [UI_SOURCES ...] [UI_LINKS ...]
#                   [OUTPUT_DIRECTORY dir] [NO_INSTALL])
# A plugin: a MODULE library <NAME>.so in <build>/lib/isolab/plugins (installed to
# lib/isolab/plugins) from Qt-free SOURCES, linked to isolab::plugin_api; the configure step fails if
# it links Qt or VTK, or compiles or includes another plugin's sources (_isolab_check_plugin_sources).
# With UI_SOURCES and the application built, its Qt panels are a second module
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
  cmake_language(EVAL CODE "cmake_language(DEFER CALL _isolab_check_plugin_sources ${target} [[${CMAKE_CURRENT_SOURCE_DIR}]])")
  cmake_language(EVAL CODE "cmake_language(DEFER CALL _isolab_check_plugin_sources ${target}_ui [[${CMAKE_CURRENT_SOURCE_DIR}]])")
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
