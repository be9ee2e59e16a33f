# test_splines: the splines plugin's libraries, headless. So far the STEP/IGES exchange
# (isolab::splines_exchange, tags [splines][step] and [splines][iges]); the reference files with
# analytic geometry and other units are written by OCCT itself inside the tests (TKPrim: its
# primitive solids).
isolab_test_suite(splines LINKS isolab::splines_exchange isolab::splines_occt TKPrim)
