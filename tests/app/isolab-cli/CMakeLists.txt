isolab_test_suite(cli LINKS isolab::synth)
add_dependencies(test_cli isolab-cli isolab-synth)
target_compile_definitions(test_cli PRIVATE ISOLAB_CLI="$<TARGET_FILE:isolab-cli>" ISOLAB_SYNTH="$<TARGET_FILE:isolab-synth>")
