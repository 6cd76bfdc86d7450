add_test(NAME tripla_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:tripla> ${PROJECT_SOURCE_DIR}/scenes)
set_tests_properties(tripla_cli PROPERTIES LABELS quick TIMEOUT 120)
add_test(NAME tripla_split_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/split_cli_test.sh $<TARGET_FILE:tripla> ${PROJECT_SOURCE_DIR}/scenes)
set_tests_properties(tripla_split_cli PROPERTIES LABELS quick TIMEOUT 120)
