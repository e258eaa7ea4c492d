cmake_minimum_required(VERSION 3.18...3.31)
project(hgaplan VERSION 0.1.0 DESCRIPTION "Hierarchical genetic path planner for planar manipulators" LANGUAGES CXX)

# Options are declared only here, all prefixed HGAPLAN_.
option(HGAPLAN_BUILD_TESTS "Build the C++ test suite (doctest, run by ctest)" ON)
if(SKBUILD)
  set(HGAPLAN_PYTHON_DEFAULT ON)
else()
  set(HGAPLAN_PYTHON_DEFAULT OFF)
endif()
option(HGAPLAN_BUILD_PYTHON "Build the pybind11 module hgaplan._core" ${HGAPLAN_PYTHON_DEFAULT})
option(HGAPLAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HGAPLAN_WERROR "Treat compiler warnings as errors" OFF)
option(HGAPLAN_UNITY_BUILD "Compile the executable's and the Python module's sources in batches (faster builds)" ON)
option(HGAPLAN_TEST_PCH "One precompiled header for the C++ tests (faster builds)" ON)
option(HGAPLAN_BUILD_OMPL "Build hga_ompl, the benchmarks' OMPL peer, when OMPL is found" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# The static core is linked into the Python module, so it must be position independent.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(HgaplanWarnings)
include(HgaplanInstall)
include(HgaplanUnity)

# All four come from Debian packages (see README); CGAL 5.5 (Debian 12) and 6.0 (Debian 13) are header-only.
# CGAL's config resets policies with its own cmake_minimum_required and then looks for Boost, so
# CMake >= 3.30 (Debian 13's 3.31) warns that CMP0167 (FindBoost removed) is unset there. Not a
# bug: FindBoost defers to Boost's own BoostConfig.cmake (Debian's libboost-dev ships it), which is
# what NEW uses directly. The default applies only where a policy is left unset, i.e. inside CGAL's
# scope; our own scope already has NEW from the 3.31 policy maximum above.
set(CMAKE_POLICY_DEFAULT_CMP0167 NEW)
find_package(CGAL REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(box2d REQUIRED)
if(box2d_VERSION VERSION_GREATER_EQUAL 3)
  # Box2D 3 is a different (C) API; the collision code uses 2.4's b2DynamicTree and shapes.
  message(FATAL_ERROR "hgaplan needs Box2D 2.4 (Debian's libbox2d-dev), found ${box2d_VERSION}")
endif()
find_package(nlohmann_json 3.9 REQUIRED)
find_package(Threads REQUIRED)
# CLI11 parses hga_plan's arguments (Debian's libcli11-dev: 2.1 on Debian 12, headers in
# /usr/include/CLI and a CMake config in /usr/share/cmake/CLI11; newer on Debian 13). Its config
# is used where it is installed, else the header alone, as CLI11 is header-only.
find_package(CLI11 2.1 CONFIG QUIET)
if(NOT TARGET CLI11::CLI11)
  find_path(HGAPLAN_CLI11_INCLUDE_DIR CLI/CLI.hpp)
  if(NOT HGAPLAN_CLI11_INCLUDE_DIR)
    message(FATAL_ERROR "CLI11 not found: install Debian's libcli11-dev (bash scripts/dev.sh does)")
  endif()
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
  target_include_directories(CLI11::CLI11 INTERFACE "${HGAPLAN_CLI11_INCLUDE_DIR}")
endif()

add_subdirectory(cpp)

# The benchmarks' OMPL peer is optional (Debian's libompl-dev). The sanitizer build turns it off:
# ctest does not run it.
if(HGAPLAN_BUILD_OMPL)
  find_package(ompl CONFIG QUIET)
  if(ompl_FOUND)
    add_subdirectory(cpp/ompl)
  else()
    message(STATUS "OMPL not found: hga_ompl is skipped")
  endif()
endif()

if(HGAPLAN_BUILD_TESTS)
  enable_testing()
  find_package(doctest REQUIRED)
  add_subdirectory(tests/cpp)
endif()

if(HGAPLAN_BUILD_PYTHON)
  add_subdirectory(bindings)
endif()
