# hga_plan decompose from ctest: the JSON keys of issue 3 on the example, and bad input (exit 2).
add_test(NAME cli_decompose_good
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hga_plan> -DARGS=decompose|${PROJECT_SOURCE_DIR}/examples/three_obstacles.json|--route|optimised
                 -DEXPECT_CODE=0
                 "-DEXPECT_STDOUT=\"edges\".*\"free_links\".*\"goal_region\".*\"intermediate_goals\".*\"regions\".*\"route\".*\"start_region\""
                 -P ${CMAKE_CURRENT_LIST_DIR}/run_and_expect.cmake)
add_test(NAME cli_decompose_bad_scenario
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hga_plan> -DARGS=decompose|${PROJECT_SOURCE_DIR}/tests/data/bad_self_intersecting.json
                 -DEXPECT_CODE=2 "-DEXPECT_STDERR=obstacles\\[1\\]" -P ${CMAKE_CURRENT_LIST_DIR}/run_and_expect.cmake)
add_test(NAME cli_decompose_bad_option
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hga_plan> -DARGS=decompose|${PROJECT_SOURCE_DIR}/examples/three_obstacles.json|--ig-spacing|-1
                 -DEXPECT_CODE=2 "-DEXPECT_STDERR=--ig-spacing" -P ${CMAKE_CURRENT_LIST_DIR}/run_and_expect.cmake)
add_test(NAME cli_decompose_no_scenario
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hga_plan> -DARGS=decompose
                 -DEXPECT_CODE=2 "-DEXPECT_STDERR=needs a SCENARIO.json" -P ${CMAKE_CURRENT_LIST_DIR}/run_and_expect.cmake)

# The help is CLI11's, generated from the options' descriptions.
add_test(NAME cli_decompose_help COMMAND hga_plan decompose --help)
set_tests_properties(cli_decompose_help PROPERTIES
  PASS_REGULAR_EXPRESSION "Usage: hga_plan decompose.*--route midpoint\\|optimised.*--ig-spacing X.*exit codes")
