# A program that embeds jibsim, built against an installed jibsim package:
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=/path/to/prefix
#   cmake --build build-example
cmake_minimum_required(VERSION 3.20)
project(jibsim_example LANGUAGES CXX)

find_package(jibsim CONFIG REQUIRED)

add_executable(jibsim_example main.cpp)
target_compile_features(jibsim_example PRIVATE cxx_std_20)
target_link_libraries(jibsim_example PRIVATE jibsim::jibsim)
