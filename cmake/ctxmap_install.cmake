# `cmake --install` and the Debian package (`cpack -G DEB`, scripts/package).
# The layout is fixed, not GNUInstallDirs': core/resources.cpp looks for the data at
# <exe dir>/../share/ctxmap/, so bin/ and share/ctxmap/ must stay siblings.

# Packaging needs only the CLI, not every test and benchmark (scripts/package builds ctxmap first).
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)

install(TARGETS ctxmap RUNTIME DESTINATION bin)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/prompts/ DESTINATION share/ctxmap/prompts)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenes/ DESTINATION share/ctxmap/scenes)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION share/ctxmap/docs)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION share/ctxmap/docs)
# Debian keeps a package's licence in /usr/share/doc/<package>/copyright.
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION share/doc/ctxmap)
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION share/doc/ctxmap RENAME copyright)

set(CPACK_PACKAGE_NAME ctxmap)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "ctxmap developers")
set(CPACK_PACKAGE_CONTACT "ctxmap maintainers <maintainers@users.noreply.ctxmap.example>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Contextual semantic maps for mobile robots: 2D laser SLAM, segmentation, VLM reasoning")
string(CONCAT CPACK_PACKAGE_DESCRIPTION
    "ctxmap builds a semantic and movability map of a hall from a robot's 2D laser scans, "
    "odometry and camera images: SLAM, a graph segmenter, clustering across views, reasoning by a "
    "vision-language model (OpenAI, Gemini or any OpenAI-compatible server), fusion and "
    "evaluation against ground truth. Prompts, the ontology and example scenes are in "
    "/usr/share/ctxmap.")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)

set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # ctxmap_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_LICENSE Apache-2.0)
# The runtime dependencies come from the libraries the binary links (dpkg-shlibdeps, dpkg-dev);
# without it, name them by hand for Debian 12.
find_program(CTXMAP_DPKG_SHLIBDEPS dpkg-shlibdeps)
if(CTXMAP_DPKG_SHLIBDEPS)
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
else()
  message(STATUS "dpkg-shlibdeps not found (install dpkg-dev): the .deb lists Debian 12 deps")
  string(CONCAT CPACK_DEBIAN_PACKAGE_DEPENDS
      "libopencv-core406, libopencv-imgproc406, libopencv-imgcodecs406, libopencv-contrib406, "
      "libyaml-cpp0.7, libtbb12, libcurl4, libssl3, libfmt9, libstdc++6, libgcc-s1, libc6")
endif()

include(CPack)
