cmake_minimum_required(VERSION 3.25)
project(castaway VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Bayesian search planning for a lost target")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CASTAWAY_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CASTAWAY_BUILD_EXAMPLES "Build the C++ API examples (examples/api), tests with CASTAWAY_BUILD_TESTS" ON)
option(CASTAWAY_BUILD_BENCHMARKS "Build the Google Benchmark programs (make turns them on)" OFF)
option(CASTAWAY_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
option(CASTAWAY_WITH_MPI "castaway evaluate splits its trials over MPI ranks (OpenMPI)" OFF)
option(CASTAWAY_BUILD_PYTHON "Build the Python module (pybind11, for /usr/bin/python3)" ON)
# The sanitizer and fuzzing builds leave it out: Python itself is not built with their runtimes.
if(CMAKE_CXX_FLAGS MATCHES "sanitize")
  set(CASTAWAY_BUILD_PYTHON OFF)
endif()

find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(NLopt REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(FFTW REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(GEOGRAPHICLIB REQUIRED IMPORTED_TARGET geographiclib)
pkg_check_modules(NETCDF REQUIRED IMPORTED_TARGET netcdf)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

add_library(castaway_warnings INTERFACE)
target_compile_options(castaway_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion)

# Position-independent code throughout: the libraries go into shared objects and Python modules too.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# The library in four layers, each a folder of src/ and include/castaway/ (src/CMakeLists.txt):
# castaway::core (the models, the search, evaluation; FFTW and NLopt), castaway::geo (positions on
# the Earth, UTC times, wind and current fields from CF NetCDF files; GeographicLib, NetCDF),
# castaway::scenario (the YAML scenario format; yaml-cpp) and castaway::report (JSON, CSV, figures,
# output folders; nlohmann-json, cairo), with castaway::castaway over all of them.
add_subdirectory(src)

# The command line as a library (main() and the command-line fuzzer call it), and the tool.
add_library(castaway_commands STATIC apps/castaway/cli.cpp apps/castaway/serve.cpp)
target_include_directories(castaway_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/apps/castaway)
target_link_libraries(castaway_commands PUBLIC castaway::castaway PRIVATE castaway_warnings CLI11::CLI11)
target_compile_definitions(castaway_commands PRIVATE CASTAWAY_VERSION="${PROJECT_VERSION}"
                           CASTAWAY_CONSOLE_BUILD_DIR="${PROJECT_BINARY_DIR}/console")
target_link_libraries(castaway_commands PRIVATE PkgConfig::HTTPLIB)
add_executable(castaway_cli apps/castaway/main.cpp)
set_target_properties(castaway_cli PROPERTIES OUTPUT_NAME castaway)
target_link_libraries(castaway_cli PRIVATE castaway_commands castaway_warnings)
if(CASTAWAY_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_link_libraries(castaway_commands PUBLIC MPI::MPI_CXX)
  target_compile_definitions(castaway_commands PUBLIC CASTAWAY_WITH_MPI=1)
endif()

include(cmake/install.cmake)
include(cmake/console.cmake)

if(CASTAWAY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The C++ API examples: five programs that check their own results, the tests example.cpp.<name>
# (registered when CASTAWAY_BUILD_TESTS enabled testing above). examples/api/CMakeLists.txt also
# builds them on their own against an installed castaway.
if(CASTAWAY_BUILD_EXAMPLES)
  add_subdirectory(examples/api)
endif()

if(CASTAWAY_BUILD_PYTHON)
  # Debian's own interpreter, which has NumPy: not another python3 that comes first on PATH.
  set(Python3_EXECUTABLE /usr/bin/python3)
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG REQUIRED)
  add_subdirectory(python)
endif()
# After the Python module: the package's Depends name the CPython it was built for.
include(cmake/package.cmake)

if(CASTAWAY_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(CASTAWAY_BUILD_FUZZERS)
  # The library itself is built with -fsanitize=fuzzer-no-link,address,undefined (CMAKE_CXX_FLAGS).
  add_executable(fuzz_scenario fuzz/fuzz_scenario.cpp)
  target_link_libraries(fuzz_scenario PRIVATE castaway::castaway)
  target_link_options(fuzz_scenario PRIVATE -fsanitize=fuzzer)
  # The command line and its output folders, in a sandbox (fuzz/fuzz_cli.cpp).
  add_executable(fuzz_cli fuzz/fuzz_cli.cpp)
  target_link_libraries(fuzz_cli PRIVATE castaway_commands)
  target_link_options(fuzz_cli PRIVATE -fsanitize=fuzzer)
endif()

# The API reference (Doxygen) and the Python module's (pydoc): `make docs` (cmake/docs.cmake).
include(cmake/docs.cmake)
