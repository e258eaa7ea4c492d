# hga_plan check from ctest: a good scenario (exit 0, summary) and bad ones (exit 2, one-line error).
add_test(NAME cli_check_good COMMAND hga_plan check "${PROJECT_SOURCE_DIR}/examples/three_obstacles.json")
set_tests_properties(cli_check_good PROPERTIES PASS_REGULAR_EXPRESSION "three_obstacles \\(valid\\).*6 links, reach 6")

# Exit code 2 and the message: run through cmake -P so both can be checked.
add_test(NAME cli_check_bad_exit_code
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hga_plan> -DARGS=check|${PROJECT_SOURCE_DIR}/tests/data/bad_self_intersecting.json
                 -DEXPECT_CODE=2 "-DEXPECT_STDERR=obstacles\\[1\\] \\(\"B\"\\): is self-intersecting: the edge vertices\\[0\\]-\\[1\\]"
                 -P ${CMAKE_CURRENT_LIST_DIR}/run_and_expect.cmake)
add_test(NAME cli_check_missing_file
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hga_plan> -DARGS=check|/nonexistent/x.json
                 -DEXPECT_CODE=2 "-DEXPECT_STDERR=cannot open the file" -P ${CMAKE_CURRENT_LIST_DIR}/run_and_expect.cmake)
add_test(NAME cli_version COMMAND hga_plan --version)
set_tests_properties(cli_version PROPERTIES PASS_REGULAR_EXPRESSION "hga_plan [0-9]+\\.[0-9]+\\.[0-9]+")
add_test(NAME cli_unknown_command
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hga_plan> -DARGS=frobnicate
                 -DEXPECT_CODE=2 "-DEXPECT_STDERR=unknown command" -P ${CMAKE_CURRENT_LIST_DIR}/run_and_expect.cmake)
# Several files: one line per file in the order given, every file checked, the exit code the worst.
set(HGAPLAN_EXAMPLES "${PROJECT_SOURCE_DIR}/examples")
set(HGAPLAN_BAD "${PROJECT_SOURCE_DIR}/tests/data/bad_self_intersecting.json")
add_test(NAME cli_check_many_good
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hga_plan>
                 "-DARGS=check|${HGAPLAN_EXAMPLES}/three_obstacles.json|${HGAPLAN_EXAMPLES}/two_obstacles.json|${HGAPLAN_EXAMPLES}/u_obstacle.json"
                 -DEXPECT_CODE=0 -DEXPECT_STDOUT_LINES=3 -DEXPECT_STDERR_LINES=0
                 "-DEXPECT_STDOUT=three_obstacles.json: valid: three_obstacles, 6 links \\(reach 6\\), 3 obstacles.*two_obstacles.json: valid: .*u_obstacle.json: valid: "
                 -P ${CMAKE_CURRENT_LIST_DIR}/run_and_expect.cmake)
add_test(NAME cli_check_many_worst_code
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hga_plan>
                 "-DARGS=check|${HGAPLAN_EXAMPLES}/three_obstacles.json|${HGAPLAN_BAD}|/nonexistent/x.json|${HGAPLAN_EXAMPLES}/u_obstacle.json"
                 -DEXPECT_CODE=2 -DEXPECT_STDOUT_LINES=2 -DEXPECT_STDERR_LINES=2
                 "-DEXPECT_STDOUT=three_obstacles.json: valid: .*u_obstacle.json: valid: "
                 "-DEXPECT_STDERR=^hga_plan: error: [^ ]*bad_self_intersecting.json: obstacles\\[1\\] \\(\"B\"\\): is self-intersecting.*hga_plan: error: /nonexistent/x.json: cannot open the file"
                 -P ${CMAKE_CURRENT_LIST_DIR}/run_and_expect.cmake)
add_test(NAME cli_check_no_file
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hga_plan> -DARGS=check
                 -DEXPECT_CODE=2 "-DEXPECT_STDERR=check needs at least one SCENARIO.json" -P ${CMAKE_CURRENT_LIST_DIR}/run_and_expect.cmake)
add_test(NAME cli_check_unknown_option
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hga_plan> "-DARGS=check|--frobnicate|${HGAPLAN_EXAMPLES}/u_obstacle.json"
                 -DEXPECT_CODE=2 "-DEXPECT_STDERR=check: unknown option '--frobnicate'" -P ${CMAKE_CURRENT_LIST_DIR}/run_and_expect.cmake)
