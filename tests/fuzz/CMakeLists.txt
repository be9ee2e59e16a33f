# Fuzzing the parsers Isolab owns. The corpus replay runs in every build (CTest label "fuzz").
# The fuzzer itself is AFL++ in its classic GCC mode (afl-g++): Debian's ITK headers accept only GCC,
# so clang's libFuzzer cannot compile the readers, and Debian's afl-gcc-fast plugin refuses the
# installed GCC 12 build. `scripts/setup --fuzz` installs AFL++; then:
#   AFL_USE_ASAN=1 cmake -S . -B build/fuzz -G Ninja -DCMAKE_C_COMPILER=afl-gcc \
#     -DCMAKE_CXX_COMPILER=afl-g++ -DISOLAB_FUZZ=ON -DISOLAB_BUILD_APP=OFF -DISOLAB_BUILD_BENCH=OFF
#   AFL_USE_ASAN=1 ninja -C build/fuzz fuzz_readers
#   afl-fuzz -i tests/fuzz/corpus -o build/fuzz/findings -V 600 -- build/fuzz/bin/fuzz_readers @@
#   afl-cmin -i build/fuzz/findings/default/queue -o NEW -- build/fuzz/bin/fuzz_readers @@  (then keep NEW as the corpus)
# The same for the mesh readers alone: ninja fuzz_meshes; afl-fuzz -i tests/fuzz/corpus-mesh ... fuzz_meshes @@
# and for the scene readers: ninja fuzz_scenes; afl-fuzz -i tests/fuzz/corpus-scene ... fuzz_scenes @@
# and for the STEP/IGES readers: ninja fuzz_step; afl-fuzz -i tests/fuzz/corpus-step -t 10000 ... fuzz_step @@
#   (OCCT itself is Debian's build, not instrumented: AFL sees and ASan checks our wrapper only)
# and for the BVH reader: ninja fuzz_bvh; afl-fuzz -i tests/fuzz/corpus-bvh ... fuzz_bvh @@
# and for the DICOMweb parsers: ninja fuzz_net; afl-fuzz -i tests/fuzz/corpus-net ... fuzz_net @@
# and for the isosurface piece files: ninja fuzz_pieces; afl-fuzz -i tests/fuzz/corpus-pieces ... fuzz_pieces @@
add_library(isolab_fuzz_targets STATIC FuzzTargets.cpp)
target_link_libraries(isolab_fuzz_targets PUBLIC isolab::volume isolab::geom PRIVATE isolab_warnings)

# The mesh readers alone (libgeom only): fuzz_meshes, corpus in corpus-mesh/.
add_library(isolab_fuzz_mesh_targets STATIC FuzzMeshTargets.cpp)
target_link_libraries(isolab_fuzz_mesh_targets PUBLIC isolab::geom PRIVATE isolab_warnings)

# The scene readers and what reads a scene after them (plugin API, ray tracer core): fuzz_scenes,
# corpus in corpus-scene/.
# A label map node's segments are read as the application reads them: its LabelMapDocument.cpp
# (Qt-free) is built in, so the harness needs no app build.
add_library(isolab_fuzz_scene_targets STATIC FuzzSceneTargets.cpp ${PROJECT_SOURCE_DIR}/app/isolab/core/LabelMapDocument.cpp)
target_include_directories(isolab_fuzz_scene_targets PRIVATE ${PROJECT_SOURCE_DIR}/app/isolab)
# writeFuzzInput lives with the mesh target (libgeom only).
target_link_libraries(isolab_fuzz_scene_targets PUBLIC isolab::plugin_api isolab::volume isolab_raytracer_core isolab_fuzz_mesh_targets
  PRIVATE nlohmann_json::nlohmann_json isolab_warnings)

# The STEP and IGES readers (plugins/splines' exchange library over OCCT): fuzz_step, corpus in
# corpus-step/. writeFuzzInput lives with the mesh target.
add_library(isolab_fuzz_step_targets STATIC FuzzStepTargets.cpp)
target_link_libraries(isolab_fuzz_step_targets PUBLIC isolab::splines_exchange isolab_fuzz_mesh_targets PRIVATE isolab_warnings)

# The BVH motion capture reader and what reads a motion after it (plugins/animation's core: FK,
# playback, the writer, IK): fuzz_bvh, corpus in corpus-bvh/. writeFuzzInput lives with the mesh target.
add_library(isolab_fuzz_bvh_targets STATIC FuzzBvhTargets.cpp)
target_link_libraries(isolab_fuzz_bvh_targets PUBLIC isolab_animation_core isolab_fuzz_mesh_targets PRIVATE isolab_warnings)

# The DICOMweb parsers (libvolume/src/net: WADO-RS multipart/related, QIDO-RS JSON to records):
# fuzz_net, corpus in corpus-net/. The internal header net/DicomWebParse.h is in libvolume/src.
add_library(isolab_fuzz_net_targets STATIC FuzzNetTargets.cpp)
target_include_directories(isolab_fuzz_net_targets PRIVATE ${PROJECT_SOURCE_DIR}/libvolume/src)
target_link_libraries(isolab_fuzz_net_targets PUBLIC isolab::volume PRIVATE nlohmann_json::nlohmann_json isolab_warnings)

# The isosurface piece files (libvolume's readPieceFile, IsoPieces.h): fuzz_pieces, corpus in
# corpus-pieces/. writeFuzzInput lives with the mesh target.
add_library(isolab_fuzz_piece_targets STATIC FuzzPieceTargets.cpp)
target_link_libraries(isolab_fuzz_piece_targets PUBLIC isolab::volume isolab_fuzz_mesh_targets PRIVATE isolab_warnings)

add_executable(test_fuzz_corpus FuzzCorpusTest.cpp)
target_link_libraries(test_fuzz_corpus PRIVATE isolab_test_main isolab_fuzz_targets isolab_fuzz_mesh_targets isolab_fuzz_scene_targets
  isolab_fuzz_step_targets isolab_fuzz_bvh_targets isolab_fuzz_net_targets isolab_fuzz_piece_targets isolab_warnings)
target_compile_definitions(test_fuzz_corpus PRIVATE ISOLAB_FUZZ_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/corpus"
  ISOLAB_FUZZ_MESH_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/corpus-mesh" ISOLAB_FUZZ_SCENE_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/corpus-scene"
  ISOLAB_FUZZ_STEP_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/corpus-step" ISOLAB_FUZZ_BVH_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/corpus-bvh"
  ISOLAB_FUZZ_NET_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/corpus-net" ISOLAB_FUZZ_PIECE_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/corpus-pieces")
catch_discover_tests(test_fuzz_corpus EXTRA_ARGS --warn NoTests TEST_PREFIX "fuzz: " PROPERTIES LABELS "fuzz")

option(ISOLAB_FUZZ "Build the fuzz_readers harness (AFL++ afl-g++, or clang libFuzzer)" OFF)
if(ISOLAB_FUZZ)
  # isolab_fuzzer(NAME TARGET_LIB [ENTRY]): an AFL++ (afl-g++) or libFuzzer (clang) executable of ENTRY.
  function(isolab_fuzzer name library)
    if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
      add_executable(${name} LibFuzzerMain.cpp)
      target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    else()
      add_executable(${name} AflMain.cpp)
    endif()
    if(ARGC GREATER 2)
      target_compile_definitions(${name} PRIVATE ISOLAB_FUZZ_TARGET=${ARGV2})
    endif()
    target_link_libraries(${name} PRIVATE ${library})
  endfunction()
  isolab_fuzzer(fuzz_readers isolab_fuzz_targets)
  # The mesh readers alone: `ninja fuzz_meshes` needs only libgeom (configure with -DISOLAB_FUZZ=ON).
  isolab_fuzzer(fuzz_meshes isolab_fuzz_mesh_targets isolab::fuzz::runMeshOne)
  # The scene readers: `ninja fuzz_scenes` (the plugin API and the ray tracer's core).
  isolab_fuzzer(fuzz_scenes isolab_fuzz_scene_targets isolab::fuzz::runSceneOne)
  # The STEP/IGES readers: `ninja fuzz_step` (libgeom and the splines exchange library; OCCT linked).
  isolab_fuzzer(fuzz_step isolab_fuzz_step_targets isolab::fuzz::runStepOne)
  # The BVH reader: `ninja fuzz_bvh` (libgeom and the animation plugin's core only).
  isolab_fuzzer(fuzz_bvh isolab_fuzz_bvh_targets isolab::fuzz::runBvhOne)
  # The DICOMweb parsers: `ninja fuzz_net` (libvolume).
  isolab_fuzzer(fuzz_net isolab_fuzz_net_targets isolab::fuzz::runNetOne)
  # The isosurface piece files: `ninja fuzz_pieces` (libvolume).
  isolab_fuzzer(fuzz_pieces isolab_fuzz_piece_targets isolab::fuzz::runPieceOne)
endif()
