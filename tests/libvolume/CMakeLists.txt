isolab_test_suite(libvolume LINKS isolab::volume)
