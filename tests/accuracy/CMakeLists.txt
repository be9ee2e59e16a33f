# docs/accuracy.md: isolab_accuracy measures the phantom isosurfaces against analytic truth;
# isolab-accuracy writes the page (scripts/accuracy); test_accuracy checks every figure against the
# truth within the stated bounds and that the page is up to date. isolab-accuracy is not installed.
add_library(isolab_accuracy STATIC Accuracy.cpp)
target_include_directories(isolab_accuracy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isolab_accuracy PUBLIC isolab::synth isolab::volume isolab::geom PRIVATE isolab_warnings)

add_executable(isolab-accuracy tool/AccuracyMain.cpp)
target_link_libraries(isolab-accuracy PRIVATE isolab_accuracy isolab_warnings)

isolab_test_suite(accuracy LINKS isolab_accuracy)
