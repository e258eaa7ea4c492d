# One ctest executable per test_<area>.cpp, all sharing one doctest main (compiled once).
add_library(hgaplan_doctest_main OBJECT doctest_main.cpp)
target_link_libraries(hgaplan_doctest_main PUBLIC doctest::doctest)
target_compile_features(hgaplan_doctest_main PUBLIC cxx_std_17)
hgaplan_sanitize_light(hgaplan_doctest_main)

# hgaplan_test_settings(<target>): what every test's sources are compiled with.
function(hgaplan_test_settings target)
  target_link_libraries(${target} PRIVATE hgaplan::core doctest::doctest)
  target_compile_definitions(${target} PRIVATE HGAPLAN_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
                                               HGAPLAN_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
  # Without -fPIE, which CMake would pass to the executables but not to the precompiled header's
  # object library (-fPIC there), making the header unusable: the compiler's default (PIE on Debian).
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF POSITION_INDEPENDENT_CODE OFF)
  hgaplan_set_warnings(${target})
endfunction()

# One precompiled header for every test executable: doctest, Eigen's core and the standard headers
# most tests include, parsed once instead of once per test. It is compiled by an object library of
# one empty source with the tests' own settings (REUSE_FROM needs identical flags), which depends on
# nothing being linked: the tests' compiles can then run beside the core's (a test executable as
# its owner would make every other test wait for that executable's link, i.e. the whole core).
# System headers only, so a change to the project's headers does not rebuild it. ccache caches
# such compiles only with CCACHE_SLOPPINESS=pch_defines,time_macros (scripts/dev.sh sets it).
# HGAPLAN_TEST_PCH=OFF turns it off.
if(HGAPLAN_TEST_PCH)
  file(CONFIGURE OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/test_pch.cpp"
       CONTENT "// The owner of the C++ tests' precompiled header (tests/cpp/CMakeLists.txt).\n")
  add_library(hgaplan_test_pch OBJECT "${CMAKE_CURRENT_BINARY_DIR}/test_pch.cpp")
  hgaplan_test_settings(hgaplan_test_pch)
  target_precompile_headers(hgaplan_test_pch PRIVATE <doctest/doctest.h> <Eigen/Core> <algorithm> <cmath>
                            <cstdint> <cstring> <random> <set> <string> <vector>)
endif()

# In the sanitizer build the tests are compiled at -O0 (hgaplan_sanitize_light): their own code
# mostly calls the core, which keeps -O1. test_global_planner checks its invariants in its own
# loops (2.8x its -O1 run time at -O0), so it keeps -O1, and therefore compiles without the
# precompiled header (made at -O0 there; GCC refuses it across optimisation levels).
set(HGAPLAN_RUN_HEAVY_TESTS test_global_planner)
if(HGAPLAN_TEST_PCH)
  hgaplan_sanitize_light(hgaplan_test_pch)
endif()

# hgaplan_add_test(<name> <source>): the project's one way to register a C++ test.
function(hgaplan_add_test name source)
  add_executable(${name} ${source} $<TARGET_OBJECTS:hgaplan_doctest_main>)
  hgaplan_test_settings(${name})
  set(heavy OFF)
  if(HGAPLAN_SANITIZE AND name IN_LIST HGAPLAN_RUN_HEAVY_TESTS)
    set(heavy ON)
  endif()
  if(NOT heavy)
    hgaplan_sanitize_light(${name})
  endif()
  if(HGAPLAN_TEST_PCH AND NOT heavy)
    target_precompile_headers(${name} REUSE_FROM hgaplan_test_pch)
  endif()
  add_test(NAME ${name} COMMAND ${name})
endfunction()

file(GLOB HGAPLAN_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp")
foreach(source IN LISTS HGAPLAN_TEST_SOURCES)
  get_filename_component(name "${source}" NAME_WE)
  hgaplan_add_test(${name} "${source}")
endforeach()

# The longest tests first (ctest -j2 starts tests by decreasing COST until its own timings exist,
# in Testing/Temporary/CTestCostData.txt), so that a fresh tree's run does not end on one of them
# alone: their seconds in the sanitizer build.
set_tests_properties(test_collision PROPERTIES COST 22)
set_tests_properties(test_chain test_global_planner PROPERTIES COST 13)
set_tests_properties(test_motion PROPERTIES COST 11)
set_tests_properties(test_genetic_solver PROPERTIES COST 7)
set_tests_properties(test_planner PROPERTIES COST 5)

# The executable is tested by running it (HiGHS style): each cli_*.cmake adds such tests.
file(GLOB HGAPLAN_CLI_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cli_*.cmake")
foreach(cli_test IN LISTS HGAPLAN_CLI_TESTS)
  include("${cli_test}")
endforeach()
