# hga_plan check from ctest: a good scenario (exit 0, summary) and bad ones (exit 2, one-line error).
add_test(NAME cli_check_good COMMAND hga_plan check "${PROJECT_SOURCE_DIR}/examples/three_obstacles.json")
set_tests_properties(cli_check_good PROPERTIES PASS_REGULAR_EXPRESSION "three_obstacles \\(valid\\).*6 links, reach 6")

# Exit code 2 and the message: run through cmake -P so both can be checked.
add_test(NAME cli_check_bad_exit_code
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hga_plan> -DARGS=check|${PROJECT_SOURCE_DIR}/tests/data/bad_self_intersecting.json
                 -DEXPECT_CODE=2 "-DEXPECT_STDERR=obstacles\\[1\\] \\(\"B\"\\): is self-intersecting: edge 0"
                 -P ${CMAKE_CURRENT_LIST_DIR}/run_and_expect.cmake)
add_test(NAME cli_check_missing_file
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hga_plan> -DARGS=check|/nonexistent/x.json
                 -DEXPECT_CODE=2 "-DEXPECT_STDERR=cannot open the file" -P ${CMAKE_CURRENT_LIST_DIR}/run_and_expect.cmake)
add_test(NAME cli_version COMMAND hga_plan --version)
set_tests_properties(cli_version PROPERTIES PASS_REGULAR_EXPRESSION "hga_plan [0-9]+\\.[0-9]+\\.[0-9]+")
add_test(NAME cli_unknown_command
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hga_plan> -DARGS=frobnicate
                 -DEXPECT_CODE=2 "-DEXPECT_STDERR=unknown command" -P ${CMAKE_CURRENT_LIST_DIR}/run_and_expect.cmake)
