# The Debian package (CPack): `cmake --build --preset release --target package` writes
# build/release/icedem_<version>_<arch>.deb with what `cmake --install` installs, under
# /usr: /usr/bin/icedem, /usr/lib/systemd/system/icedem.service, /usr/share/doc/icedem.
# Its Depends come from dpkg-shlibdeps (the shared libraries the executable links:
# libsqlite3-0, libssl3, libpq5, libstdc++6, ...). tests/cli/package_test.sh unpacks it
# into a temporary root and runs a job with the installed binary.
set(CPACK_GENERATOR "DEB")
set(CPACK_PACKAGE_NAME "icedem")
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGE_CONTACT "icedem maintainers <maintainers@icedem.invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_DEBIAN_FILE_NAME "DEB-DEFAULT")
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_PACKAGE_PRIORITY "optional")
string(CONCAT CPACK_DEBIAN_PACKAGE_DESCRIPTION
       "${PROJECT_DESCRIPTION}\n"
       " icedem runs 2-D discrete element simulations of managed sea ice against a\n"
       " moored floating platform and serves the loads over HTTP (icedem serve), or\n"
       " runs them locally (icedem run, study, validate).")
find_program(ICEDEM_DPKG_SHLIBDEPS dpkg-shlibdeps)
if(ICEDEM_DPKG_SHLIBDEPS)
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
else()
  # dpkg-dev absent: the runtime libraries of Debian 12 by name.
  set(CPACK_DEBIAN_PACKAGE_DEPENDS "libc6, libstdc++6, libgcc-s1, libsqlite3-0, libssl3, libpq5")
endif()
set(CPACK_STRIP_FILES ON)
include(CPack)
