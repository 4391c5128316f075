# The Debian package: `cpack -G DEB` in the build folder gives heft_<version>_amd64.deb. Runtime
# dependencies are computed by dpkg-shlibdeps from the linked libraries, not listed by hand.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME heft)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "Heft developers")
set(CPACK_PACKAGE_CONTACT "Heft developers <heft-dev@users.noreply.github.com>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "teach a robot to recognise objects by manipulating them")
set(CPACK_PACKAGE_DESCRIPTION "Heft runs supervised learning sessions in which a robot arm moves an object \
before a stereo camera: stereo SIFT features are tracked as 3D trajectories, separated from the arm \
and the background, and stored in an object feature database that recognises the objects in \
clutter. It includes a simulated stereo rig with an arm and the experiments of Sushkov and Sammut \
(2011).")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Mesa's drivers are loaded at run time (dlopen), so dpkg-shlibdeps cannot see them.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libgl1-mesa-dri")
set(CPACK_INSTALL_DEFAULT_DIRECTORY_PERMISSIONS
    OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
include(CPack)
