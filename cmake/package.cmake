# SPDX-License-Identifier: Apache-2.0
# The Debian package (`./quadsoccer package`, i.e. cpack -G DEB in the build folder): every
# install() rule of the project in one package, prefix /usr, written into the build folder.
# Its Depends are derived from the installed programs by dpkg-shlibdeps (Cyclone DDS, ODE,
# OpenCV, SQLite, zstd, yaml-cpp, ...) plus what the installed scripts run.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME quadsoccer)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "quadsoccer")
set(QS_PACKAGE_MAINTAINER "quadsoccer maintainers <maintainers@quadsoccer.invalid>" CACHE STRING
  "the Debian package's Maintainer field (name <address>)")
set(CPACK_PACKAGE_CONTACT "${QS_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "simulated quadruped robots playing RoboCup-98 legged-league soccer over DDS")
set(CPACK_PACKAGE_DESCRIPTION
  "Every robot is its own process talking IDL-typed samples over Eclipse Cyclone DDS; an ODE\n\
referee-simulator owns the physics and the ball; a monitor records every topic into SQLite.\n\
License: Apache-2.0. Start with: quadsoccer match --red 1 --blue 1 --duration 5 --no-log")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_OUTPUT_FILE_PREFIX ${PROJECT_BINARY_DIR})
set(CPACK_PACKAGE_DIRECTORY ${PROJECT_BINARY_DIR}/cpack)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
find_program(QS_DPKG_SHLIBDEPS dpkg-shlibdeps)
if(QS_DPKG_SHLIBDEPS)
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
  set(QS_DEB_LIBRARIES "")
else()
  # without dpkg-shlibdeps: the bookworm packages of the libraries the programs link
  set(QS_DEB_LIBRARIES "libddsc0debian, libode8, libopencv-core406, libopencv-imgproc406, \
libopencv-imgcodecs406, libsqlite3-0, libzstd1, libyaml-cpp0.7, libtinyxml2-9, libspdlog1.10, \
libfmt9, libstdc++6, libc6, ")
endif()
# what the installed scripts and the front command run: the learning experiment (Python with
# yaml and matplotlib), the loopback-only network namespace (unshare, ip), secure init (openssl)
set(CPACK_DEBIAN_PACKAGE_DEPENDS
  "${QS_DEB_LIBRARIES}python3, python3-yaml, python3-matplotlib, iproute2, util-linux, openssl")

# Debian's copyright file, machine-readable (DEP-5), with the SPDX licence name
set(QS_DEB_COPYRIGHT ${PROJECT_BINARY_DIR}/debian-copyright)
file(WRITE ${QS_DEB_COPYRIGHT}
  "Format: https://www.debian.org/doc/packaging-manuals/copyright-format/1.0/\n"
  "Upstream-Name: quadsoccer\n\n"
  "Files: *\nCopyright: the quadsoccer authors\nLicense: Apache-2.0\n"
  " On Debian systems the full text is in /usr/share/common-licenses/Apache-2.0.\n")
install(FILES ${QS_DEB_COPYRIGHT} DESTINATION ${CMAKE_INSTALL_DOCDIR} RENAME copyright
  COMPONENT runtime)

include(CPack)
