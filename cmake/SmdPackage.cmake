# Installs the exported targets and a package config so that consumers can write
#   find_package(smd CONFIG REQUIRED)   target_link_libraries(app PRIVATE smd::smd)
include(CMakePackageConfigHelpers)
set(SMD_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/smd)
install(EXPORT smdTargets NAMESPACE smd:: DESTINATION ${SMD_CMAKE_DIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/smdConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/smdConfig.cmake INSTALL_DESTINATION ${SMD_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/smdConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/smdConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/smdConfigVersion.cmake
  DESTINATION ${SMD_CMAKE_DIR})
