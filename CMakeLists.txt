cmake_minimum_required(VERSION 3.25)
project(blinkspot VERSION 1.0.0 LANGUAGES C CXX)

# C++17 throughout: Debian's SystemC is built as C++17 (../shared/notes/toolchain.md).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(BLINKSPOT_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(BLINKSPOT_WITH_RTL "Build the Verilated RTL, co-simulation and the rtl engine (slow)" ON)
option(BLINKSPOT_WITH_LONG_TESTS "Register the longer regression tests with CTest" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(BlinkspotHelpers)

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Catch2 2 REQUIRED)
if(BLINKSPOT_WITH_RTL)
  find_package(verilator REQUIRED HINTS /usr/share/verilator $ENV{VERILATOR_ROOT})
endif()

include(CTest)
include(Catch)

set(BLINKSPOT_RTL_DIR ${CMAKE_CURRENT_SOURCE_DIR}/rtl)
if(BLINKSPOT_WITH_RTL)
  blinkspot_rtl_digest(BLINKSPOT_RTL_DIGEST_DEFINE)
endif()

add_subdirectory(cmodel)
add_subdirectory(host)
add_subdirectory(sim)
add_subdirectory(host/cli)
add_subdirectory(testbenches)
