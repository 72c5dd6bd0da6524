# Installation and the Debian package (cpack -G DEB in the build directory; README "Deploying on
# robots"): the processes in /usr/bin, the configuration in /etc/react (conffiles: an upgrade
# keeps the operator's edits), the systemd units, the sysctl.d file for the DDS socket buffers.
# The package's postinst creates the `react` system user the units run as.
include(GNUInstallDirs)

install(TARGETS react_agent react_manager react_sim_bridge react_inspect
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

set(REACT_ETC /etc/react)
install(FILES ${PROJECT_SOURCE_DIR}/config/react.yaml ${PROJECT_SOURCE_DIR}/config/fleet.yaml
              ${PROJECT_SOURCE_DIR}/config/vehicle.yaml ${PROJECT_SOURCE_DIR}/config/planner.yaml
              ${CMAKE_CURRENT_SOURCE_DIR}/systemd/react.env
        DESTINATION ${REACT_ETC})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/config/dds ${PROJECT_SOURCE_DIR}/config/scenarios
                  ${PROJECT_SOURCE_DIR}/config/maps
        DESTINATION ${REACT_ETC})
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/systemd/react-agent@.service
              ${CMAKE_CURRENT_SOURCE_DIR}/systemd/react-manager.service
              ${CMAKE_CURRENT_SOURCE_DIR}/systemd/react-sim-bridge.service
              ${CMAKE_CURRENT_SOURCE_DIR}/systemd/react-discovery-server.service
              ${CMAKE_CURRENT_SOURCE_DIR}/systemd/react.target
        DESTINATION lib/systemd/system)
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/systemd/60-react-dds.conf
        DESTINATION lib/sysctl.d)
# DDS Security's files are made on the operator's machine (README, "DDS Security").
install(PROGRAMS ${CMAKE_CURRENT_SOURCE_DIR}/security/make_security.sh
        DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/react-fleet)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/docs/configuration.md
        DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/doc/react-fleet)

# Every file installed in /etc is a conffile (Debian policy 10.7.3).
file(GLOB_RECURSE react_etc_files CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/config
     ${PROJECT_SOURCE_DIR}/config/*)
set(react_conffiles "${REACT_ETC}/react.env\n")
foreach(f IN LISTS react_etc_files)
  string(APPEND react_conffiles "${REACT_ETC}/${f}\n")
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/conffiles "${react_conffiles}")

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME react-fleet)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_CONTACT "REACT fleet developers <react-fleet@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
# The shared libraries' packages (Fast DDS, Ceres, OpenCV, ...) from dpkg-shlibdeps.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS adduser)
# The units need systemd on a robot (a container runs the processes without it),
# and fastdds-tools for the Discovery Server (react-discovery-server.service).
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "systemd, fastdds-tools")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${CMAKE_CURRENT_SOURCE_DIR}/debian/postinst
                                       ${CMAKE_CURRENT_BINARY_DIR}/conffiles)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
