# hga_plan plan from ctest: exit 0 with a summary and a result file, 1 when planning fails (the
# result still written, with the reason), 2 on bad input, and --help. The scenes are written into
# the build tree here so that these tests do not depend on the examples' contents.
set(HGAPLAN_PLAN_OK "${CMAKE_CURRENT_BINARY_DIR}/plan_three_links.json")
file(WRITE "${HGAPLAN_PLAN_OK}" [=[{"name": "three-links", "workspace": {"bounds": [-4, -1, 4, 4]},
 "obstacles": [{"name": "P", "vertices": [[-0.5, 2.2], [0.5, 2.2], [0.5, 3.0], [-0.5, 3.0]]},
               {"name": "Q", "vertices": [[2.2, -0.8], [3.0, -0.8], [3.0, -0.2], [2.2, -0.2]]}],
 "robot": {"base": [0, 0], "links": [1.2, 1.0, 0.8]},
 "start": [0.2, 0.3, 0.3], "goal": [-2.0, 1.2], "planner": {"seed": 1}}
]=])
set(HGAPLAN_PLAN_WALLED "${CMAKE_CURRENT_BINARY_DIR}/plan_walled_off.json")
file(WRITE "${HGAPLAN_PLAN_WALLED}" [=[{"name": "walled-off", "workspace": {"bounds": [-5, -1, 5, 5]},
 "obstacles": [{"name": "wall", "vertices": [[-5, 2.0], [5, 2.0], [5, 2.3], [-5, 2.3]]}],
 "robot": {"base": [0, 0], "links": [0.6, 0.6, 0.6, 0.6, 0.6, 0.6]},
 "start": [0, 0, 0, 0, 0, 0], "goal": [0.0, 3.0]}
]=])
set(HGAPLAN_PLAN_OUT "${CMAKE_CURRENT_BINARY_DIR}/plan_result")
set(HGAPLAN_RUN "${CMAKE_CURRENT_LIST_DIR}/run_and_expect.cmake")
# Bad input: cli_plan_NAME runs hga_plan with ARGS (run_and_expect's a|b|c) and expects exit 2
# and a one-line error matching STDERR.
function(cli_plan_refused name args stderr)
  add_test(NAME cli_plan_${name} COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hga_plan> "-DARGS=${args}"
                                 -DEXPECT_CODE=2 "-DEXPECT_STDERR=${stderr}" -P ${HGAPLAN_RUN})
endfunction()

add_test(NAME cli_plan_success
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hga_plan>
                 "-DARGS=plan|${HGAPLAN_PLAN_OK}|-o|${HGAPLAN_PLAN_OUT}_ok.json|--threads|2|--seed|3|--body-guidance|false|--direct|false"
                 -DEXPECT_CODE=0 "-DEXPECT_STDOUT=plan: success.*10 of 10 IGs reached.*invalid motions 0.*seed 3"
                 "-DEXPECT_STDERR=IG 10 of 10: reached" -P ${HGAPLAN_RUN})
add_test(NAME cli_plan_result_written COMMAND ${CMAKE_COMMAND} -E cat "${HGAPLAN_PLAN_OUT}_ok.json")
set_tests_properties(cli_plan_result_written PROPERTIES DEPENDS cli_plan_success
                     PASS_REGULAR_EXPRESSION "\"success\": true.*\"per_goal\".*\"options\".*\"seed\": 3")
add_test(NAME cli_plan_quiet_conventional
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hga_plan>
                 "-DARGS=plan|${HGAPLAN_PLAN_OK}|--quiet|--mode|conventional|--population=100|--max-generations|800|--seed|2"
                 -DEXPECT_CODE=0 "-DEXPECT_STDOUT=^{.*\"mode\": \"conventional\"" "-DEXPECT_STDERR=mode conventional" -P ${HGAPLAN_RUN})
add_test(NAME cli_plan_json_to_stdout
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hga_plan> "-DARGS=plan|${HGAPLAN_PLAN_OK}|-q|-o|-"
                 -DEXPECT_CODE=0 "-DEXPECT_STDOUT=^{.*\"configurations\"" "-DEXPECT_STDERR=plan: success"
                 -P ${HGAPLAN_RUN})
# Without -o the result JSON goes to stdout, as with '-o -': the progress and the summary to stderr.
add_test(NAME cli_plan_json_to_stdout_without_output
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hga_plan> "-DARGS=plan|${HGAPLAN_PLAN_OK}|--seed|3"
                 -DEXPECT_CODE=0 "-DEXPECT_STDOUT=^{.*\"success\": true.*\"seed\": 3.*}"
                 "-DEXPECT_STDERR=^global: [0-9]+ intermediate goals.*: reached after .*plan: success" -P ${HGAPLAN_RUN})
add_test(NAME cli_plan_failure_exit_1
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hga_plan>
                 "-DARGS=plan|${HGAPLAN_PLAN_WALLED}|-q|-o|${HGAPLAN_PLAN_OUT}_failed.json"
                 -DEXPECT_CODE=1 "-DEXPECT_STDOUT=plan: FAILED: no route" -P ${HGAPLAN_RUN})
add_test(NAME cli_plan_failure_result_written COMMAND ${CMAKE_COMMAND} -E cat "${HGAPLAN_PLAN_OUT}_failed.json")
set_tests_properties(cli_plan_failure_result_written PROPERTIES DEPENDS cli_plan_failure_exit_1
                     PASS_REGULAR_EXPRESSION "\"success\": false.*\"reason\": \"no route")
add_test(NAME cli_plan_time_limit_exit_1
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hga_plan> "-DARGS=plan|${HGAPLAN_PLAN_OK}|-q|--time-limit|1e-7"
                 -DEXPECT_CODE=1 "-DEXPECT_STDOUT=\"reason\": \"time limit" "-DEXPECT_STDERR=plan: FAILED: time limit" -P ${HGAPLAN_RUN})
cli_plan_refused(bad_option_value "plan|${HGAPLAN_PLAN_OK}|--population|1" "--population: planner.population")
cli_plan_refused(bad_mode "plan|${HGAPLAN_PLAN_OK}|--mode|fast" "--mode")
cli_plan_refused(not_a_number "plan|${HGAPLAN_PLAN_OK}|--seed|abc" "--seed: expects a number")
cli_plan_refused(unknown_flag "plan|${HGAPLAN_PLAN_OK}|--frobnicate" "unknown option '--frobnicate'")
add_test(NAME cli_plan_missing_file
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hga_plan> "-DARGS=plan|/nonexistent/x.json"
                 -DEXPECT_CODE=2 -P ${HGAPLAN_RUN})
cli_plan_refused(no_scenario "plan" "needs a SCENARIO.json")
add_test(NAME cli_plan_help COMMAND hga_plan plan --help)
set_tests_properties(cli_plan_help PROPERTIES PASS_REGULAR_EXPRESSION "usage: hga_plan plan SCENARIO.json.*exit codes")
add_test(NAME cli_plan_version COMMAND hga_plan plan --version)
set_tests_properties(cli_plan_version PROPERTIES PASS_REGULAR_EXPRESSION "hga_plan [0-9]+\\.[0-9]+\\.[0-9]+")
# The paper's single greedy pass and Step 0, by flags: the options block says what was used.
add_test(NAME cli_plan_paper_seeding_flags
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hga_plan>
                 "-DARGS=plan|${HGAPLAN_PLAN_OK}|-q|-o|-|--backtracks|0|--seed-from-start|false|--shift-inherited=false"
                 -DEXPECT_CODE=0
                 "-DEXPECT_STDOUT=\"backtracks\": 0.*\"seed_from_start\": false.*\"shift_inherited\": false" -P ${HGAPLAN_RUN})
cli_plan_refused(boolean_flag_needs_true_or_false "plan|${HGAPLAN_PLAN_OK}|--shift-inherited|1"
                 "--shift-inherited: expects true or false, got '1'")
