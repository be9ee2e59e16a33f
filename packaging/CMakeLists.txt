# Packaging (CPack .deb and .tar.gz) is completed by the packaging issue; the basics live here.
set(CPACK_PACKAGE_NAME isolab)
set(CPACK_PACKAGE_VENDOR "Isolab")
set(CPACK_PACKAGE_CONTACT "Isolab developers <isolab@localhost>")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_GENERATOR "TGZ")
include(CPack)
