# Group "outputs" of the third hostile pass (tests/hostile/outputs_test.sh): a failed --force
# commit keeps every old output (02), kill -9 at every step of a commit (03), leftovers
# without O_TMPFILE (04), non-UTF-8 paths in the reports (16), names too long (17). Item 03
# kills about 70 runs and six longer renders (about 20 s), so it is slow; the rest take
# a few seconds.
foreach(_item 02_failed_force_commit 03_kill_any_moment 04_no_tmpfile_leftovers 16_non_utf8_report
              17_long_names)
    string(SUBSTRING ${_item} 0 2 _number)
    add_test(NAME tripla_hostile3_outputs_${_item}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/outputs_test.sh ${_number} $<TARGET_FILE:tripla>
                     ${PROJECT_SOURCE_DIR}/scenes)
    if(_number STREQUAL "03")
        set_tests_properties(tripla_hostile3_outputs_${_item} PROPERTIES LABELS "slow;regression" TIMEOUT 300)
    else()
        set_tests_properties(tripla_hostile3_outputs_${_item} PROPERTIES LABELS "quick;regression" TIMEOUT 120)
    endif()
endforeach()
