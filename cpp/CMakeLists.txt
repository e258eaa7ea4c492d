# The core library: every consumer (module, executable, tests) links this one target.
# Sources are globbed per area so that a new .cpp in cpp/src/<area>/ needs no CMake edit.
file(GLOB HGAPLAN_CORE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*/*.cpp")
add_library(hgaplan_core STATIC ${HGAPLAN_CORE_SOURCES})
add_library(hgaplan::core ALIAS hgaplan_core)
target_compile_features(hgaplan_core PUBLIC cxx_std_17)
set_target_properties(hgaplan_core PROPERTIES CXX_EXTENSIONS OFF)
target_include_directories(hgaplan_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>)
# Eigen is PUBLIC: public headers use Eigen types for configurations and point arrays.
# CGAL, Box2D and nlohmann_json are PRIVATE: they appear only in .cpp files.
target_link_libraries(hgaplan_core
  PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE CGAL::CGAL box2d::box2d nlohmann_json::nlohmann_json)
target_compile_definitions(hgaplan_core PRIVATE CGAL_DISABLE_ROUNDING_MATH_CHECK)
hgaplan_set_warnings(hgaplan_core)
hgaplan_sanitize(hgaplan_core)
# The JSON reader and writer: compile-heavy (nlohmann_json), cheap to run (cmake/HgaplanWarnings.cmake).
hgaplan_sanitize_light(hgaplan_core src/scenario/parse.cpp src/planner/plan_json.cpp)

configure_file(version.hpp.in "${CMAKE_CURRENT_BINARY_DIR}/generated/hgaplan/version.hpp" @ONLY)

# The executable: argument parsing and JSON I/O only; the work is in the core.
file(GLOB HGAPLAN_APP_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp")
add_executable(hga_plan ${HGAPLAN_APP_SOURCES})
# CLI11 and nlohmann_json are PRIVATE: only the executable's argument parsing and output use them.
target_link_libraries(hga_plan PRIVATE hgaplan::core CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(hga_plan PROPERTIES CXX_EXTENSIONS OFF)
# Its sources all parse CLI11 and most nlohmann_json, header-only libraries whose inline functions
# every translation unit compiles again: a unity build compiles them once per batch. Two batches,
# so that both cores of a 2-core machine have one.
hgaplan_unity_groups(hga_plan
  app_a app/cmd_plan.cpp app/cmd_options.cpp app/hga_plan.cpp
  app_b app/flags.cpp app/cmd_decompose.cpp app/cmd_check.cpp)
hgaplan_set_warnings(hga_plan)
# Argument parsing and I/O: compile-heavy (CLI11, nlohmann_json), cheap to run.
hgaplan_sanitize_light(hga_plan)

hgaplan_install_program(hga_plan)

if(SKBUILD)
  # The example scenarios ship inside the package: hgaplan.example_path("three_obstacles").
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/examples/" DESTINATION hgaplan/examples FILES_MATCHING PATTERN "*.json")
endif()
