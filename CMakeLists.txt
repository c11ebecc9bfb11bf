cmake_minimum_required(VERSION 3.20)
project(jibsim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(JIBSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(JIBSIM_BUILD_BENCH "Build the Google Benchmark suite" ON)

# robustness builds (docs/VERIFICATION.md, "The sanitizer build"): every target with
# AddressSanitizer and UndefinedBehaviorSanitizer (any undefined behaviour aborts), or only
# the library and the libFuzzer target fuzz_scenario (clang), also with both sanitizers
option(JIBSIM_SANITIZE "Build every target with -fsanitize=address,undefined" OFF)
option(JIBSIM_FUZZ "Build only the library and tests/fuzz/fuzz_scenario (needs clang)" OFF)
if(JIBSIM_SANITIZE OR JIBSIM_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(JIBSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "JIBSIM_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
  set(JIBSIM_BUILD_TESTS OFF CACHE BOOL "" FORCE)
  set(JIBSIM_BUILD_BENCH OFF CACHE BOOL "" FORCE)
endif()

include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS 6 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(NLopt 2.7 REQUIRED)  # valve timing optimisation

# the shipped paper scenario, embedded in the binary as the default
set(JIBSIM_PAPER_TOML ${CMAKE_SOURCE_DIR}/scenarios/paper2020.toml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${JIBSIM_PAPER_TOML})
file(READ ${JIBSIM_PAPER_TOML} JIBSIM_PAPER_TOML_TEXT)
configure_file(cmake/embedded_scenario.cpp.in ${CMAKE_BINARY_DIR}/generated/embedded_scenario.cpp @ONLY)

file(GLOB_RECURSE JIBSIM_LIB_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(jibsim_lib STATIC ${JIBSIM_LIB_SOURCES} ${CMAKE_BINARY_DIR}/generated/embedded_scenario.cpp)
add_library(jibsim::jibsim ALIAS jibsim_lib)
# include/ holds the public headers only (installed); src/ the internal ones
target_include_directories(jibsim_lib
  PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE src)
target_compile_definitions(jibsim_lib PUBLIC JIBSIM_VERSION="${PROJECT_VERSION}")
target_compile_options(jibsim_lib PRIVATE -Wall -Wextra -Wpedantic)
# Eigen and nlohmann_json appear in the public headers; the others only in src/
target_link_libraries(jibsim_lib
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared
          SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
          tomlplusplus::tomlplusplus fmt::fmt)
target_link_libraries(jibsim_lib PRIVATE ${NLOPT_LIBRARIES})

file(GLOB JIBSIM_APP_SOURCES CONFIGURE_DEPENDS cli/*.cpp)
# the command line on the public headers only (include/, through jibsim_lib)
add_executable(jibsim ${JIBSIM_APP_SOURCES})
target_link_libraries(jibsim PRIVATE jibsim_lib CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
target_compile_options(jibsim PRIVATE -Wall -Wextra -Wpedantic)

if(JIBSIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  file(GLOB JIBSIM_TEST_SOURCES CONFIGURE_DEPENDS tests/*.cpp)
  # the tool's table of option flags is tested with the library's errors
  add_executable(jibsim_tests ${JIBSIM_TEST_SOURCES} cli/option_names.cpp)
  target_include_directories(jibsim_tests PRIVATE src cli)
  target_link_libraries(jibsim_tests PRIVATE jibsim_lib GTest::gtest_main
    tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json fmt::fmt)
  target_compile_definitions(jibsim_tests PRIVATE
    JIBSIM_BINARY="$<TARGET_FILE:jibsim>"
    JIBSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(jibsim_tests jibsim)
  include(GoogleTest)
  gtest_discover_tests(jibsim_tests DISCOVERY_TIMEOUT 60)

  # the installed package (cmake/install.cmake): examples/cpp and every public header
  # built against a temporary install prefix, the example's output checked by
  # jibsim_check_example against simulate()
  add_executable(jibsim_check_example tests/install/check_example.cpp)
  target_link_libraries(jibsim_check_example PRIVATE jibsim_lib)
  target_compile_options(jibsim_check_example PRIVATE -Wall -Wextra -Wpedantic)
  add_dependencies(jibsim_tests jibsim_check_example)
  add_test(NAME install.example
    COMMAND bash ${CMAKE_SOURCE_DIR}/tests/install/run.sh ${CMAKE_BINARY_DIR}
            $<TARGET_FILE:jibsim_check_example> "${CMAKE_CXX_COMPILER_LAUNCHER}")
  set_tests_properties(install.example PROPERTIES TIMEOUT 600)

  # the rule of the layers (docs/ARCHITECTURE.md): no include of a layer above, cli/ and
  # python/ on the public headers only
  add_test(NAME layers.includes_point_down
    COMMAND python3 ${CMAKE_SOURCE_DIR}/scripts/check_layers.py ${CMAKE_SOURCE_DIR})
  # what jibsim run writes for every shipped scenario, byte for byte as tests/output_digests.txt
  add_test(NAME outputs.shipped_scenarios
    COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/output_digests.sh $<TARGET_FILE:jibsim>
            ${CMAKE_BINARY_DIR}/output-digests ${CMAKE_SOURCE_DIR}/tests/output_digests.txt)
  set_tests_properties(outputs.shipped_scenarios PROPERTIES TIMEOUT 300)

  # the slewing crane's equations derived symbolically (tests/sympy, Debian's python3-sympy)
  # against the library's at random states, through the probe tests/tools/slewing_probe
  add_executable(slewing_probe tests/tools/slewing_probe.cpp)
  target_link_libraries(slewing_probe PRIVATE jibsim_lib nlohmann_json::nlohmann_json)
  target_compile_options(slewing_probe PRIVATE -Wall -Wextra -Wpedantic)
  add_dependencies(jibsim_tests slewing_probe)
  # (Debian's interpreter, where python3-sympy installs)
  set(JIBSIM_SYMPY_PYTHON python3)
  if(EXISTS /usr/bin/python3)
    set(JIBSIM_SYMPY_PYTHON /usr/bin/python3)
  endif()
  add_test(NAME slewing.sympy_lagrangian
    COMMAND ${JIBSIM_SYMPY_PYTHON} ${CMAKE_SOURCE_DIR}/tests/sympy/slewing_lagrangian.py $<TARGET_FILE:slewing_probe>)
  set_tests_properties(slewing.sympy_lagrangian PROPERTIES TIMEOUT 300)

  # scripts/compare_models.py (docs/MODEL.md §13) from a directory other than the
  # repository's: it finds the shipped scenario beside itself
  find_program(JIBSIM_PYTHON3 python3)
  if(JIBSIM_PYTHON3)
    add_test(NAME scripts.compare_models_from_another_directory
      COMMAND ${JIBSIM_PYTHON3} ${CMAKE_SOURCE_DIR}/scripts/compare_models.py $<TARGET_FILE:jibsim>
              ${CMAKE_BINARY_DIR}/compare-models
      WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
    set_tests_properties(scripts.compare_models_from_another_directory PROPERTIES TIMEOUT 300)
  endif()
endif()

if(JIBSIM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB JIBSIM_BENCH_SOURCES CONFIGURE_DEPENDS bench/*.cpp)
  if(JIBSIM_BENCH_SOURCES)
    add_executable(jibsim_bench ${JIBSIM_BENCH_SOURCES})
    target_include_directories(jibsim_bench PRIVATE src)  # the internal evaluate.hpp
    target_link_libraries(jibsim_bench PRIVATE jibsim_lib benchmark::benchmark
      nlohmann_json::nlohmann_json)
    # the shipped scenarios (BM_ClosedLoopCost reads scenarios/paper2020_tip_control.toml)
    target_compile_definitions(jibsim_bench PRIVATE JIBSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  endif()
endif()

# ---------------------------------------------------------------------------------------
# reports: the page's script and style embedded in the library, zlib for the
# PNG checks of the tests, and the headless-Chromium test of report.html
set(JIBSIM_REPORT_JS ${CMAKE_SOURCE_DIR}/src/report/assets/report.js)
set(JIBSIM_REPORT_CSS ${CMAKE_SOURCE_DIR}/src/report/assets/report.css)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${JIBSIM_REPORT_JS} ${JIBSIM_REPORT_CSS})
file(READ ${JIBSIM_REPORT_JS} JIBSIM_REPORT_JS_TEXT)
file(READ ${JIBSIM_REPORT_CSS} JIBSIM_REPORT_CSS_TEXT)
configure_file(cmake/report_assets.cpp.in ${CMAKE_BINARY_DIR}/generated/report_assets.cpp @ONLY)
target_sources(jibsim_lib PRIVATE ${CMAKE_BINARY_DIR}/generated/report_assets.cpp)

if(JIBSIM_BUILD_TESTS)
  find_package(ZLIB REQUIRED)
  target_link_libraries(jibsim_tests PRIVATE ZLIB::ZLIB)
endif()

option(JIBSIM_BROWSER_TESTS "Test report.html in headless Chromium (needs node, chromium, npm ci in tests/browser)" OFF)
if(JIBSIM_BROWSER_TESTS AND JIBSIM_BUILD_TESTS)
  find_program(JIBSIM_NODE node REQUIRED)
  add_test(NAME browser.report_html
    COMMAND ${JIBSIM_NODE} ${CMAKE_SOURCE_DIR}/tests/browser/report_test.mjs
            $<TARGET_FILE:jibsim> ${CMAKE_BINARY_DIR}/browser-test)
  set_tests_properties(browser.report_html PROPERTIES LABELS browser TIMEOUT 300)
  # the layout of report.html and study.html at 900, 1400 and 1920 px wide
  add_test(NAME browser.layout
    COMMAND ${JIBSIM_NODE} ${CMAKE_SOURCE_DIR}/tests/browser/layout_test.mjs
            $<TARGET_FILE:jibsim> ${CMAKE_BINARY_DIR}/browser-layout-test)
  set_tests_properties(browser.layout PROPERTIES LABELS browser TIMEOUT 300)
  add_test(NAME browser.view3d
    COMMAND ${JIBSIM_NODE} ${CMAKE_SOURCE_DIR}/tests/browser/view3d_test.mjs
            $<TARGET_FILE:jibsim> ${CMAKE_BINARY_DIR}/browser-view3d-test)
  set_tests_properties(browser.view3d PROPERTIES LABELS browser TIMEOUT 300)
endif()

# ---------------------------------------------------------------------------------------
# the libFuzzer target of the scenario parser and the --set overrides; the tool
# itself is left out of this build
if(JIBSIM_FUZZ)
  set_target_properties(jibsim PROPERTIES EXCLUDE_FROM_ALL ON)
  add_executable(fuzz_scenario tests/fuzz/fuzz_scenario.cpp)
  target_link_libraries(fuzz_scenario PRIVATE jibsim_lib nlohmann_json::nlohmann_json)
  target_link_options(fuzz_scenario PRIVATE -fsanitize=fuzzer)
  add_executable(fuzz_cli tests/fuzz/fuzz_cli.cpp)  # --set values, sweep axes, specs, journal rows
  target_include_directories(fuzz_cli PRIVATE src)   # the internal io/sweep_journal.hpp
  target_link_libraries(fuzz_cli PRIVATE jibsim_lib)
  target_link_options(fuzz_cli PRIVATE -fsanitize=fuzzer)
endif()

# ---------------------------------------------------------------------------------------
# the Python module (python/): on when Debian's pybind11-dev is installed; built
# for Debian's interpreter unless -DPython_EXECUTABLE says otherwise
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
# (not in the sanitizer and fuzz builds: an instrumented module cannot be loaded into
# Debian's uninstrumented interpreter)
set(JIBSIM_PYTHON_DEFAULT ${pybind11_FOUND})
if(JIBSIM_SANITIZE OR JIBSIM_FUZZ)
  set(JIBSIM_PYTHON_DEFAULT OFF)
endif()
option(JIBSIM_BUILD_PYTHON "Build the Python module jibsim (python/)" ${JIBSIM_PYTHON_DEFAULT})
if(JIBSIM_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# the documentation as a user copies it, and the set-up and packaging of the first hour
if(JIBSIM_BUILD_TESTS)
  # scripts/setup.sh builds the tool and the module (not the tests) and links jibsim onto
  # the PATH; run with a stand-in cmake in a copy of the scripts
  add_test(NAME scripts.setup_builds_the_tool_first
    COMMAND bash ${CMAKE_SOURCE_DIR}/tests/install/setup_test.sh ${CMAKE_BINARY_DIR}/setup-test)
  # the numbers README.md and the docs quote from the study and the paper's run
  add_test(NAME docs.numbers
    COMMAND python3 ${CMAKE_SOURCE_DIR}/scripts/check_doc_numbers.py $<TARGET_FILE:jibsim>
            ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/doc-numbers)
  set_tests_properties(docs.numbers PROPERTIES TIMEOUT 300)
  # scripts/compare_outputs.py on two output directories of this version
  add_test(NAME scripts.compare_outputs_of_this_version
    COMMAND bash ${CMAKE_SOURCE_DIR}/tests/install/compare_outputs_test.sh $<TARGET_FILE:jibsim>
            ${CMAKE_BINARY_DIR}/compare-outputs)
  set_tests_properties(scripts.compare_outputs_of_this_version PROPERTIES TIMEOUT 300)
  # examples/slurm_sweep.sh run by hand as its header shows: two shards, then the merge
  add_test(NAME examples.slurm_sweep_by_hand
    COMMAND bash ${CMAKE_SOURCE_DIR}/tests/install/slurm_sweep_by_hand.sh $<TARGET_FILE:jibsim>
            ${CMAKE_BINARY_DIR}/slurm-sweep-by-hand)
  if(JIBSIM_BUILD_PYTHON)
    # every code block of README.md, docs/ and examples/ (docs/README.md, "Code blocks")
    add_test(NAME docs.code_blocks
      COMMAND ${Python_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/check_doc_blocks.py ${CMAKE_SOURCE_DIR}
              ${CMAKE_BINARY_DIR} ${CMAKE_BINARY_DIR}/doc-blocks)
    set_tests_properties(docs.code_blocks PROPERTIES TIMEOUT 900)
    # `pip install --no-build-isolation .` into a fresh virtual environment, then import
    add_test(NAME python.pip_install
      COMMAND bash ${CMAKE_SOURCE_DIR}/tests/install/pip_install.sh ${CMAKE_BINARY_DIR}/pip-install-test
              ${CMAKE_BINARY_DIR})
    set_tests_properties(python.pip_install PROPERTIES TIMEOUT 600)
  endif()
endif()

# ---------------------------------------------------------------------------------------
# the installable C++ package: cmake --install build --prefix P
include(cmake/install.cmake)
