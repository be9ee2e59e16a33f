find_package(Catch2 2.13 REQUIRED)
include(Catch)

add_library(isolab_test_main STATIC TestMain.cpp)
target_link_libraries(isolab_test_main PUBLIC Catch2::Catch2)
target_include_directories(isolab_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(isolab_test_main PUBLIC
  ISOLAB_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  ISOLAB_BINARY_DIR="${CMAKE_BINARY_DIR}")

# isolab_test_suite(NAME LINKS ...): one Catch2 executable of every *.cpp in the folder, its cases
# registered with CTest under the label NAME.
function(isolab_test_suite name)
  cmake_parse_arguments(ARG "" "" "LINKS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  add_executable(test_${name} ${sources})
  target_link_libraries(test_${name} PRIVATE isolab_test_main ${ARG_LINKS} nlohmann_json::nlohmann_json isolab_warnings)
  catch_discover_tests(test_${name} EXTRA_ARGS --warn NoTests TEST_PREFIX "${name}: " PROPERTIES LABELS "${name}")
endfunction()

add_subdirectory(libgeom)
add_subdirectory(libvolume)
add_subdirectory(synth)
add_subdirectory(cli)
add_subdirectory(plugins)
add_subdirectory(raytracer)
add_subdirectory(povray)
add_subdirectory(golden)
add_subdirectory(accuracy)
add_subdirectory(fuzz)
add_subdirectory(packaging)
if(ISOLAB_BUILD_APP)
  add_subdirectory(app)
  add_subdirectory(view)
endif()
