# install.cmake - install rules and the CMake package config of jibsim:
#   cmake --install build --prefix P
# installs the public headers (include/jibsim), the library, the jibsim tool and
# P/lib/cmake/jibsim/{jibsim-config,jibsim-config-version,jibsim-targets}.cmake, so that
#   find_package(jibsim CONFIG REQUIRED)
#   target_link_libraries(app PRIVATE jibsim::jibsim)
# works with CMAKE_PREFIX_PATH=P (examples/cpp).
#
# The library stays static: the tool, the tests and the benchmarks link it as before
# (no -fPIC in the integrator's right-hand side, no run-time search path for an
# installed tool), and its consumers need no more than the Debian packages that
# building jibsim needs anyway. A static library carries its private dependencies
# into the consumer's link line, so jibsim-config.cmake finds every one of them.
include(CMakePackageConfigHelpers)

set(JIBSIM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/jibsim)

# the library under the name jibsim::jibsim, the tool beside it
set_target_properties(jibsim_lib PROPERTIES EXPORT_NAME jibsim OUTPUT_NAME jibsim)
install(TARGETS jibsim_lib EXPORT jibsim-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(NOT JIBSIM_FUZZ)
  install(TARGETS jibsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# the public headers: everything under include/ (internal headers live in src/)
install(DIRECTORY include/jibsim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp")

# the package config, its version file and the exported targets
install(EXPORT jibsim-targets NAMESPACE jibsim:: DESTINATION ${JIBSIM_CMAKE_DIR})
configure_package_config_file(cmake/jibsim-config.cmake.in
  ${CMAKE_BINARY_DIR}/generated/jibsim-config.cmake
  INSTALL_DESTINATION ${JIBSIM_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/generated/jibsim-config-version.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/generated/jibsim-config.cmake
              ${CMAKE_BINARY_DIR}/generated/jibsim-config-version.cmake
        DESTINATION ${JIBSIM_CMAKE_DIR})

# a sanitized library (JIBSIM_SANITIZE) needs the sanitizer runtimes in its consumers'
# link too, so the exported target carries the option
if(JIBSIM_SANITIZE)
  target_link_options(jibsim_lib INTERFACE -fsanitize=address,undefined)
endif()
