# Group `options` of the third hostile pass (tests/hostile/options_test.sh): float options
# that are not finite (08), environments that overflow once scaled (09), exposures that
# overflow (10), preview formats (11), merges of parts rendered with other options (12),
# and tools/slurm/submit_render.sh's frame names (13) and option forms (14), checked against
# a fake sbatch. Each takes a few seconds.
set(_options_items
    08_nonfinite_floats 09_env_overflow 10_exposure_overflow 11_preview_format
    12_merge_options 13_slurm_frame_names 14_slurm_option_forms)
foreach(_item IN LISTS _options_items)
    string(SUBSTRING ${_item} 0 2 _number)
    add_test(NAME tripla_hostile3_options_${_item}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/options_test.sh ${_number} $<TARGET_FILE:tripla>
                     ${PROJECT_SOURCE_DIR})
    set_tests_properties(tripla_hostile3_options_${_item} PROPERTIES LABELS "quick;regression" TIMEOUT 120)
endforeach()
