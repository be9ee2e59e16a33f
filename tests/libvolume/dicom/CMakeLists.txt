# Real-world DICOM files: written by DCMTK's and GDCM's tools (installed by scripts/setup), read by
# libvolume and compared with the truth and with DCMTK's decoder.
find_package(DCMTK CONFIG REQUIRED)
isolab_test_suite(dicom LINKS isolab::volume DCMTK::dcmimage DCMTK::dcmimgle DCMTK::dcmjpeg DCMTK::dcmjpls DCMTK::dcmdata)
