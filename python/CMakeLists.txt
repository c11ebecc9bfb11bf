# python/ - the Python module `jibsim`: pybind11 bindings over the library API,
# its type stub, and the unittest suite run by CTest with the real interpreter.
#
# The module is one extension module built into ${CMAKE_BINARY_DIR}/python with its stub
# jibsim.pyi beside it; scripts/setup.sh puts that directory on the path of .venv.

# the static library goes into a shared module: position-independent code
set_target_properties(jibsim_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)

file(GLOB JIBSIM_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(jibsim_python MODULE ${JIBSIM_PYTHON_SOURCES})
target_link_libraries(jibsim_python PRIVATE jibsim_lib nlohmann_json::nlohmann_json)
target_compile_options(jibsim_python PRIVATE -Wall -Wextra -Wpedantic)
set(JIBSIM_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
set_target_properties(jibsim_python PROPERTIES
  OUTPUT_NAME jibsim
  LIBRARY_OUTPUT_DIRECTORY ${JIBSIM_PYTHON_DIR})

# the type stub beside the module, kept up to date at build time
add_custom_command(TARGET jibsim_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/jibsim.pyi
          ${JIBSIM_PYTHON_DIR}/jibsim.pyi)

# `cmake --install build --component python --prefix P`: the module and its stub into
# P's site-packages (not part of the default install)
set(JIBSIM_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}/dist-packages"
    CACHE STRING "Where the Python module is installed, relative to the prefix")
install(TARGETS jibsim_python LIBRARY DESTINATION ${JIBSIM_PYTHON_INSTALL_DIR}
        COMPONENT python EXCLUDE_FROM_ALL)
install(FILES jibsim.pyi DESTINATION ${JIBSIM_PYTHON_INSTALL_DIR}
        COMPONENT python EXCLUDE_FROM_ALL)

# the Python tests with the interpreter the module was built for: python.jibsim (every
# binding, test_jibsim.py) and python.examples (examples/python run as scripts, their
# output checked; pandas, matplotlib)
if(JIBSIM_BUILD_TESTS)
  foreach(suite jibsim examples)
    add_test(NAME python.${suite}
      COMMAND ${Python_EXECUTABLE} -m unittest -v test_${suite}
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(python.${suite} PROPERTIES
      ENVIRONMENT "PYTHONPATH=${JIBSIM_PYTHON_DIR};JIBSIM_SOURCE_DIR=${CMAKE_SOURCE_DIR};JIBSIM_BINARY=$<TARGET_FILE:jibsim>"
      TIMEOUT 600)
  endforeach()
endif()
