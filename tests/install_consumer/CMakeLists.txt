# A project outside castaway's tree that uses an installed castaway (tests/install_package.cmake
# installs it into a scratch prefix and builds this against it with CMAKE_PREFIX_PATH).
cmake_minimum_required(VERSION 3.25)
project(castaway_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# The version file: a castaway of another minor version is not this one.
find_package(castaway 0.2 CONFIG QUIET)
if(castaway_FOUND)
  message(FATAL_ERROR "find_package(castaway 0.2) accepted castaway ${castaway_VERSION}")
endif()
find_package(castaway 0.1 CONFIG REQUIRED)
message(STATUS "castaway ${castaway_VERSION} from ${castaway_DIR}")

# Every layer, through castaway::castaway: a scenario from YAML text, flown, its summary as JSON.
add_executable(consumer_scenario scenario.cpp)
target_link_libraries(consumer_scenario PRIVATE castaway::castaway)
# The core library alone: a search built in code.
add_executable(consumer_core core.cpp)
target_link_libraries(consumer_core PRIVATE castaway::core)
