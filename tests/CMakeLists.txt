find_package(Catch2 2.13 REQUIRED)
include(Catch)

add_library(isolab_test_main STATIC TestMain.cpp)
target_link_libraries(isolab_test_main PUBLIC Catch2::Catch2)
target_include_directories(isolab_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(isolab_test_main PUBLIC
  ISOLAB_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  ISOLAB_BINARY_DIR="${CMAKE_BINARY_DIR}")

# isolab_test_suite(NAME [DIRS d...] LINKS ...): one Catch2 executable of every *.cpp in the folder
# (and in the sub-folders DIRS, each mirroring a part of the code tree), its cases registered with
# CTest under the label NAME.
function(isolab_test_suite name)
  cmake_parse_arguments(ARG "" "" "LINKS;DIRS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  foreach(dir ${ARG_DIRS})
    file(GLOB dir_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
    list(APPEND sources ${dir_sources})
  endforeach()
  add_executable(test_${name} ${sources})
  target_link_libraries(test_${name} PRIVATE isolab_test_main ${ARG_LINKS} nlohmann_json::nlohmann_json isolab_warnings)
  catch_discover_tests(test_${name} EXTRA_ARGS --warn NoTests TEST_PREFIX "${name}: " PROPERTIES LABELS "${name}")
endfunction()

# The tree mirrors the code: tests/libgeom, tests/libvolume, tests/data-synth, tests/plugins/<plugin>
# (tests/plugins/raytracer with its POV-Ray comparison), tests/app/<program>; then the suites that
# cut across it (golden files, the accuracy report, fuzzing, packaging).
add_subdirectory(libgeom)
add_subdirectory(libvolume)
add_subdirectory(data-synth)
add_subdirectory(plugins)
add_subdirectory(app)
add_subdirectory(golden)
add_subdirectory(accuracy)
add_subdirectory(fuzz)
add_subdirectory(packaging)
add_subdirectory(paraview)  # the ParaView plugin under MPI (plugins/paraview, built by scripts/build)
