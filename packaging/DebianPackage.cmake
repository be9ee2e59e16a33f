# What every Isolab .deb shares (packaging/CMakeLists.txt for isolab and isolab-dev,
# plugins/paraview/cmake/Package.cmake for isolab-paraview): vendor and maintainer, Debian's file
# name, section, priority, xz, strict control permissions, Depends from dpkg-shlibdeps, stripping.
set(CPACK_PACKAGE_VENDOR "Isolab")
# The maintainer in the .deb's control file. The project has no public address yet; lintian's
# bogus-mail-host is overridden for the default only (packaging/lintian-notes.md).
set(ISOLAB_PACKAGE_MAINTAINER "Isolab developers <isolab@localhost>" CACHE STRING "Maintainer: field of the .deb")
set(CPACK_PACKAGE_CONTACT "${ISOLAB_PACKAGE_MAINTAINER}")
set(CPACK_STRIP_FILES ON)
# Debian: prefix /usr (CPack's default for DEB), name <package>_<version>_<arch>.deb.
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_COMPRESSION_TYPE xz)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
# Depends: exactly what dpkg-shlibdeps finds in the linked libraries (docs/packaging.md, "Dependencies").
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
