# deploy: systemd units, environment file, launch script and the install rules
# that place binaries, configs, DDS profiles and units (`cmake --install build`).
set(MAPUNC_SYSTEMD_UNIT_DIR "${CMAKE_INSTALL_PREFIX}/lib/systemd/system"
    CACHE PATH "Where `cmake --install` puts the mapunc systemd units")
set(MAPUNC_VEHICLE_PARTICIPANT_PROFILE "mapunc_vehicle"
    CACHE STRING "Participant profile in deploy/dds/vehicle.xml named by the environment file")

# Paths the units and the environment file refer to (absolute, after install).
set(MAPUNC_BIN_DIR "${CMAKE_INSTALL_FULL_BINDIR}")
set(MAPUNC_CONF_DIR "${CMAKE_INSTALL_FULL_SYSCONFDIR}/mapunc")
set(MAPUNC_DATA_DIR "${CMAKE_INSTALL_FULL_DATADIR}/mapunc")
set(MAPUNC_DOC_DIR "${CMAKE_INSTALL_FULL_DOCDIR}")

set(MAPUNC_SERVICES bridge mapper predictor)
set(units)
foreach(svc ${MAPUNC_SERVICES})
  configure_file(systemd/mapunc-${svc}.service.in systemd/mapunc-${svc}.service @ONLY)
  list(APPEND units ${CMAKE_CURRENT_BINARY_DIR}/systemd/mapunc-${svc}.service)
endforeach()
configure_file(systemd/mapunc.target.in systemd/mapunc.target @ONLY)
list(APPEND units ${CMAKE_CURRENT_BINARY_DIR}/systemd/mapunc.target)
configure_file(env/mapunc.env.in env/mapunc.env @ONLY)

# Binaries: the services (when their targets exist) and the mapunc tool.
foreach(svc ${MAPUNC_SERVICES})
  if(TARGET mapunc-${svc})
    install(TARGETS mapunc-${svc} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()
install(PROGRAMS launch.sh DESTINATION ${CMAKE_INSTALL_BINDIR} RENAME mapunc-launch)

# Units and the environment file (kept when already there: it holds site settings).
install(FILES ${units} DESTINATION ${MAPUNC_SYSTEMD_UNIT_DIR})
install(CODE "
  # file(INSTALL) adds DESTDIR itself; the existence check must add it.
  set(conf \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_SYSCONFDIR}/mapunc\")
  if(EXISTS \"\$ENV{DESTDIR}\${conf}/mapunc.env\")
    message(STATUS \"Keeping existing: \$ENV{DESTDIR}\${conf}/mapunc.env\")
  else()
    file(INSTALL \"${CMAKE_CURRENT_BINARY_DIR}/env/mapunc.env\" DESTINATION \"\${conf}\")
  endif()")

# Service configs (editable) and DDS profiles (data). The data dir mirrors the
# repository layout, so configs' relative profiles_file paths resolve from the
# services' working directory.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs/ DESTINATION ${CMAKE_INSTALL_SYSCONFDIR}/mapunc
        FILES_MATCHING PATTERN "*.yaml" PATTERN "dds" EXCLUDE)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/mapunc/configs)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/deploy/dds DESTINATION ${CMAKE_INSTALL_DATADIR}/mapunc/deploy)
if(EXISTS ${PROJECT_SOURCE_DIR}/docs/deploy.md)
  install(FILES ${PROJECT_SOURCE_DIR}/docs/deploy.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
endif()
