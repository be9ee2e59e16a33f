# Fuzzing the parsers Isolab owns. The corpus replay runs in every build (CTest label "fuzz");
# the libFuzzer binary needs clang, with our libraries instrumented too:
#   cmake -S . -B build/fuzz -G Ninja -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
#     -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined" -DISOLAB_FUZZ=ON \
#     -DISOLAB_BUILD_APP=OFF -DISOLAB_BUILD_BENCH=OFF
#   ninja -C build/fuzz fuzz_readers && build/fuzz/bin/fuzz_readers -max_total_time=600 NEW_DIR tests/fuzz/corpus
# (then merge: fuzz_readers -merge=1 tests/fuzz/corpus NEW_DIR keeps the corpus minimal)
add_library(isolab_fuzz_targets STATIC FuzzTargets.cpp)
target_link_libraries(isolab_fuzz_targets PUBLIC isolab::volume isolab::geom PRIVATE isolab_warnings)

add_executable(test_fuzz_corpus FuzzCorpusTest.cpp)
target_link_libraries(test_fuzz_corpus PRIVATE isolab_test_main isolab_fuzz_targets isolab_warnings)
target_compile_definitions(test_fuzz_corpus PRIVATE ISOLAB_FUZZ_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/corpus")
catch_discover_tests(test_fuzz_corpus TEST_PREFIX "fuzz: " PROPERTIES LABELS "fuzz")

option(ISOLAB_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(ISOLAB_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ISOLAB_FUZZ needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14)")
  endif()
  add_executable(fuzz_readers LibFuzzerMain.cpp)
  target_link_libraries(fuzz_readers PRIVATE isolab_fuzz_targets)
  target_link_options(fuzz_readers PRIVATE -fsanitize=fuzzer,address,undefined)
endif()
