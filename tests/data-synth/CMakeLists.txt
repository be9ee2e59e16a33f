isolab_test_suite(synth LINKS isolab::synth)
