find_package(Catch2 2.13 REQUIRED)
include(Catch)

add_library(isolab_test_main STATIC TestMain.cpp)
target_link_libraries(isolab_test_main PUBLIC Catch2::Catch2)
target_include_directories(isolab_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(isolab_test_main PUBLIC
  ISOLAB_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  ISOLAB_BINARY_DIR="${CMAKE_BINARY_DIR}")

add_subdirectory(libgeom)
add_subdirectory(libvolume)
add_subdirectory(synth)
add_subdirectory(cli)
add_subdirectory(fuzz)
if(ISOLAB_BUILD_APP)
  add_subdirectory(app)
endif()
