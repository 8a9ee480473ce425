# `cmake --install build --prefix P`: the fieldtrack executable, the headers under
# P/include/fieldtrack, the static libraries, and a CMake package (P/lib/cmake/fieldtrack) with
# the namespaced targets fieldtrack::engine, ::terrain, ::vehicle, ::estimator, ::controller and
# fieldtrack::plugin (headers only, for run-time plug-ins). A separate project then does
#   find_package(fieldtrack CONFIG REQUIRED)
#   target_link_libraries(mine PRIVATE fieldtrack::plugin)
include(CMakePackageConfigHelpers)

set(FIELDTRACK_EXPORTED ft_engine ft_terrain ft_vehicle ft_estimator ft_controller ft_plugin)
foreach(t ${FIELDTRACK_EXPORTED})
  string(REPLACE "ft_" "" export_name ${t})
  set_target_properties(${t} PROPERTIES EXPORT_NAME ${export_name})
endforeach()

install(TARGETS fieldtrack RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ${FIELDTRACK_EXPORTED} EXPORT fieldtrackTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(dir engine terrain vehicle estimator controller experiments)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION ${FIELDTRACK_INSTALL_INCLUDEDIR}/${dir}
          FILES_MATCHING PATTERN "*.h")
endforeach()
install(FILES ${PROJECT_BINARY_DIR}/generated/fieldtrack/version.h
        DESTINATION ${FIELDTRACK_INSTALL_INCLUDEDIR}/fieldtrack)

set(FIELDTRACK_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/fieldtrack)
install(EXPORT fieldtrackTargets NAMESPACE fieldtrack:: DESTINATION ${FIELDTRACK_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/fieldtrackConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/fieldtrackConfig.cmake
                              INSTALL_DESTINATION ${FIELDTRACK_CMAKE_DIR}
                              PATH_VARS CMAKE_INSTALL_BINDIR)
# A plug-in must be built against exactly the version that loads it.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/fieldtrackConfigVersion.cmake
                                 COMPATIBILITY ExactVersion)
install(FILES ${PROJECT_BINARY_DIR}/fieldtrackConfig.cmake
              ${PROJECT_BINARY_DIR}/fieldtrackConfigVersion.cmake
        DESTINATION ${FIELDTRACK_CMAKE_DIR})
