# One translation unit per installed public header, each including its header twice
# and nothing else, compiled against an installed jibsim package only: every public
# header is self-contained, has an include guard, and includes no header that is
# not installed (the internal ones of src/).
#   cmake -S tests/install/headers -B B -DCMAKE_PREFIX_PATH=PREFIX && cmake --build B
cmake_minimum_required(VERSION 3.20)
project(jibsim_header_check LANGUAGES CXX)

find_package(jibsim CONFIG REQUIRED)

# the installed headers, found where the package says its headers are
get_target_property(jibsim_includes jibsim::jibsim INTERFACE_INCLUDE_DIRECTORIES)
list(GET jibsim_includes 0 jibsim_include_dir)
file(GLOB_RECURSE jibsim_headers RELATIVE ${jibsim_include_dir} ${jibsim_include_dir}/jibsim/*.hpp)
if(NOT jibsim_headers)
  message(FATAL_ERROR "no headers under ${jibsim_include_dir}/jibsim")
endif()

set(units)
foreach(header IN LISTS jibsim_headers)
  string(MAKE_C_IDENTIFIER ${header} name)
  set(unit ${CMAKE_BINARY_DIR}/units/${name}.cpp)
  file(WRITE ${unit} "#include <${header}>\n#include <${header}>\n")
  list(APPEND units ${unit})
endforeach()

add_library(jibsim_header_check OBJECT ${units})
target_compile_features(jibsim_header_check PRIVATE cxx_std_20)
target_compile_options(jibsim_header_check PRIVATE -Wall -Wextra -Wpedantic -Werror)
target_link_libraries(jibsim_header_check PRIVATE jibsim::jibsim)
