# The C++ API examples (README.md beside this file): five programs, each checking its own result and
# exiting non-zero when it is wrong, registered as the tests example.cpp.<name>. Built two ways:
#   - inside castaway's tree: the top-level CMakeLists.txt adds this folder (CASTAWAY_BUILD_EXAMPLES),
#     where castaway::castaway and castaway_warnings are targets already;
#   - on their own, against an installed castaway:
#       cmake -S examples/api -B build-examples -DCMAKE_PREFIX_PATH=<the install prefix>
#       cmake --build build-examples && ctest --test-dir build-examples
cmake_minimum_required(VERSION 3.25)

if(NOT TARGET castaway::castaway)
  project(castaway_api_examples LANGUAGES CXX DESCRIPTION "castaway's C++ API examples")
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  find_package(castaway 0.1 CONFIG REQUIRED)
  message(STATUS "castaway ${castaway_VERSION} from ${castaway_DIR}")
  enable_testing()
endif()

# The warnings castaway's own code is built with (the top-level CMakeLists.txt defines them).
if(NOT TARGET castaway_warnings)
  add_library(castaway_warnings INTERFACE)
  target_compile_options(castaway_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                         -Wno-sign-conversion)
endif()

# The scenario files of examples 04 and 05 (the repository's examples/ folder, beside this one) and
# where an example writes when no output folder is given.
cmake_path(GET CMAKE_CURRENT_SOURCE_DIR PARENT_PATH castaway_examples_dir)
set(castaway_example_out ${CMAKE_CURRENT_BINARY_DIR}/out)

set(castaway_api_examples 01_paper_fig4 02_custom_sensor 03_several_aircraft 04_evaluate_and_compare
    05_geographic_search)
foreach(example IN LISTS castaway_api_examples)
  set(target example_cpp_${example})
  add_executable(${target} ${example}.cpp)
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ${example})
  target_link_libraries(${target} PRIVATE castaway::castaway castaway_warnings)
  target_compile_definitions(${target} PRIVATE CASTAWAY_EXAMPLES_DIR="${castaway_examples_dir}"
                             CASTAWAY_EXAMPLE_OUT="${castaway_example_out}/${example}")
endforeach()

# Each example's test: its exit status, its outputs written into the build tree (the first argument);
# the geographic search is also given its scenario file, from the repository's examples/ folder.
foreach(example IN LISTS castaway_api_examples)
  set(arguments ${castaway_example_out}/${example})
  if(example STREQUAL "05_geographic_search")
    list(APPEND arguments ${castaway_examples_dir}/raft-geo-point.yaml)
  endif()
  add_test(NAME example.cpp.${example} COMMAND example_cpp_${example} ${arguments}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(example.cpp.${example} PROPERTIES LABELS example TIMEOUT 300)
endforeach()
