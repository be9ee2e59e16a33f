isolab_test_suite(libgeom LINKS isolab::geom)
