# One ctest executable per test_<area>.cpp, all sharing one doctest main (compiled once).
add_library(hgaplan_doctest_main OBJECT doctest_main.cpp)
target_link_libraries(hgaplan_doctest_main PUBLIC doctest::doctest)
target_compile_features(hgaplan_doctest_main PUBLIC cxx_std_17)

# hgaplan_add_test(<name> <source>): the project's one way to register a C++ test.
function(hgaplan_add_test name source)
  add_executable(${name} ${source} $<TARGET_OBJECTS:hgaplan_doctest_main>)
  target_link_libraries(${name} PRIVATE hgaplan::core doctest::doctest)
  target_compile_definitions(${name} PRIVATE HGAPLAN_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
                                             HGAPLAN_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
  set_target_properties(${name} PROPERTIES CXX_EXTENSIONS OFF)
  hgaplan_set_warnings(${name})
  add_test(NAME ${name} COMMAND ${name})
endfunction()

file(GLOB HGAPLAN_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp")
foreach(source IN LISTS HGAPLAN_TEST_SOURCES)
  get_filename_component(name "${source}" NAME_WE)
  hgaplan_add_test(${name} "${source}")
endforeach()

# The executable is tested by running it (HiGHS style): each cli_*.cmake adds such tests.
file(GLOB HGAPLAN_CLI_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cli_*.cmake")
foreach(cli_test IN LISTS HGAPLAN_CLI_TESTS)
  include("${cli_test}")
endforeach()
