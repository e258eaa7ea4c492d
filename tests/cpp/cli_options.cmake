# hga_plan options prints the option table; the README's options section must be its output.
add_test(NAME cli_options_table
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hga_plan> -DARGS=options -DEXPECT_CODE=0
                 "-DEXPECT_STDOUT=^\\| option \\| default \\| range \\| meaning \\|.*\\| `population` \\| 100 \\| 2 \\.\\. 100000 \\|"
                 -P ${CMAKE_CURRENT_LIST_DIR}/run_and_expect.cmake)
add_test(NAME readme_options_up_to_date
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:hga_plan> -DREADME=${PROJECT_SOURCE_DIR}/README.md
                 -P ${CMAKE_CURRENT_LIST_DIR}/readme_options.cmake)
