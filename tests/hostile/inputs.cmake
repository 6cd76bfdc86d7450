# The inputs group (tests/hostile/inputs_test.sh; scenes from inputs_gen.py): what counts as
# an input and may never be an output (01), URIs kept inside the scene's folder (15), decoder
# text kept off stderr (18), names from files escaped (19).
foreach(_item 01_outputs_are_not_inputs 15_uri_inside_folder 18_png_decoder_quiet 19_names_escaped)
    string(SUBSTRING ${_item} 0 2 _number)
    add_test(NAME tripla_hostile3_inputs_${_item}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/inputs_test.sh ${_number} $<TARGET_FILE:tripla>
                     ${PROJECT_SOURCE_DIR}/scenes)
    set_tests_properties(tripla_hostile3_inputs_${_item} PROPERTIES LABELS "quick;regression" TIMEOUT 120)
endforeach()
# Under LeakSanitizer: OpenImageIO's own leak on a corrupt PNG (lsan_openimageio.supp).
set_tests_properties(tripla_hostile3_inputs_18_png_decoder_quiet PROPERTIES
                     ENVIRONMENT "LSAN_OPTIONS=print_suppressions=0:suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan_openimageio.supp")
