# data-synth: phantoms and scenes with analytic truth (no Qt, no VTK).
isolab_library(isolab_synth isolab::synth
  SOURCES src/Phantoms.cpp src/Truth.cpp src/Shapes.cpp src/Sampler.cpp
  PUBLIC_LINKS isolab::volume
  PRIVATE_LINKS nlohmann_json::nlohmann_json
)
add_executable(isolab-synth src/main.cpp)
target_link_libraries(isolab-synth PRIVATE isolab::synth nlohmann_json::nlohmann_json isolab_warnings)
install(TARGETS isolab-synth RUNTIME DESTINATION bin)
