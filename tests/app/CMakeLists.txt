# `tripla --info` on valid and malformed scenes, through the built binary (GoogleTest).
tripla_add_tests(tripla_tests_app LABEL quick TIMEOUT 60 SOURCES cli_test.cpp)
target_compile_definitions(tripla_tests_app PRIVATE
    TRIPLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TRIPLA_APP="$<TARGET_FILE:tripla>")
add_dependencies(tripla_tests_app tripla)
add_test(NAME tripla_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:tripla> ${PROJECT_SOURCE_DIR}/scenes)
set_tests_properties(tripla_cli PROPERTIES LABELS quick TIMEOUT 120)
add_test(NAME tripla_split_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/split_cli_test.sh $<TARGET_FILE:tripla> ${PROJECT_SOURCE_DIR}/scenes)
set_tests_properties(tripla_split_cli PROPERTIES LABELS quick TIMEOUT 120)
# A one-node Slurm cluster from Debian's packages renders a frame in parts
# (tools/slurm/submit_render.sh). Up to 15 minutes for installing the packages on a new
# machine; the render itself takes well under a minute. Exit 77: skipped, with the reason.
add_test(NAME tripla_slurm_cluster COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_cluster_test.sh $<TARGET_FILE:tripla> ${PROJECT_SOURCE_DIR})
set_tests_properties(tripla_slurm_cluster PROPERTIES LABELS slow TIMEOUT 1500 SKIP_RETURN_CODE 77)
add_test(NAME tripla_image_diff_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/image_diff_test.sh $<TARGET_FILE:tripla>
                                            $<TARGET_FILE:tripla_image_diff> ${PROJECT_SOURCE_DIR}/scenes)
set_tests_properties(tripla_image_diff_cli PROPERTIES LABELS quick TIMEOUT 120)
# The tools' bad command lines: exit 2 and one line (tools/cli/parse_command_line.h), for each
# tool this build has (the benchmarks, the study and gen_env only with TRIPLA_BUILD_TOOLS, and
# not when they are only checked: TRIPLA_TOOLS_SYNTAX_ONLY builds no executable).
set(_cli_tools $<TARGET_FILE:tripla_image_diff>)
foreach(_tool tripla_bench_rays tripla_gen_env tripla_study)
    if(TARGET ${_tool} AND NOT TRIPLA_TOOLS_SYNTAX_ONLY)
        list(APPEND _cli_tools $<TARGET_FILE:${_tool}>)
    endif()
endforeach()
add_test(NAME tripla_tools_bad_command_line COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools_cli_test.sh ${_cli_tools})
set_tests_properties(tripla_tools_bad_command_line PROPERTIES LABELS quick TIMEOUT 60)
# tripla must not link OpenImageIO (its ~260 libraries cost 0.4 s of start-up); it
# is dlopen'ed from libtripla_oiio.so on first use. readelf must list tripla's other needs
# (libtbb), so a broken readelf cannot pass the test.
add_test(NAME tripla_does_not_link_openimageio
         COMMAND sh -c "readelf -d \"$1\" | grep NEEDED | grep -q libtbb && ! readelf -d \"$1\" | grep NEEDED | grep -i openimageio"
                 check $<TARGET_FILE:tripla>)
set_tests_properties(tripla_does_not_link_openimageio PROPERTIES LABELS quick TIMEOUT 30)
# The hostile inputs, one entry per item (tests/app/hostile_input_test.sh; inputs from
# hostile_gen.py). Item 5 interrupts two renders after a second each and item 4 loads a 2048²
# texture, so those two are slow; the rest take a second or two.
set(_hostile_items
    01_nested_json 02_unbounded_read 03_scene_hash 04_memory_budget 05_temporaries
    06_distinct_outputs 07_outputs_checked_first 08_failed_write 09_force_regular_only
    10_float_overflow 11_degenerate_camera 12_aspect_ratio_cap 13_messages 14_threads_clamp
    15_glb_version 16_env_map)
foreach(_item IN LISTS _hostile_items)
    string(SUBSTRING ${_item} 0 2 _number)
    add_test(NAME tripla_hostile_${_item}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hostile_input_test.sh ${_number} $<TARGET_FILE:tripla>
                     ${PROJECT_SOURCE_DIR}/scenes)
    if(_number STREQUAL "04" OR _number STREQUAL "05")
        set_tests_properties(tripla_hostile_${_item} PROPERTIES LABELS "slow;regression" TIMEOUT 300)
    else()
        set_tests_properties(tripla_hostile_${_item} PROPERTIES LABELS "quick;regression" TIMEOUT 120)
    endif()
endforeach()
# Layers only point down: no area of core/ includes a header of a higher area or of another
# area of its rank (tools/check_layers.py holds the ranks). The second entry runs the check on
# tiny trees with one bad include each, so a check that always passed would fail here.
add_test(NAME tripla_layers
         COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/check_layers.py ${PROJECT_SOURCE_DIR}/core)
set_tests_properties(tripla_layers PROPERTIES LABELS quick TIMEOUT 30)
add_test(NAME tripla_layers_check_fails
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_layers_test.sh
                 ${PROJECT_SOURCE_DIR}/tools/check_layers.py)
set_tests_properties(tripla_layers_check_fails PROPERTIES LABELS quick TIMEOUT 30)
# The peer race table's arithmetic (slope fit, the reference's share of the relMSE removed,
# the efficiency ratio) on numbers with known answers; no renderer runs, about 0.2 s of CPU.
add_test(NAME tripla_peer_race_table_math
         COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/peer_race/race_table_test.py)
set_tests_properties(tripla_peer_race_table_math PROPERTIES LABELS quick TIMEOUT 30)
# EXT_mesh_gpu_instancing and EXT_texture_webp on the command line (gpu_instancing_test.sh;
# scenes from gpu_instancing_gen.py). The allowance is the peak RSS beyond --max-memory that
# no estimate counts, tripla's code and libraries: 7-10 MB without OpenImageIO, 139 MB with
# it (ASan + UBSan: 25 and 218 MB), measured with /usr/bin/time -v on the 2-core AMD EPYC guest.
# `million` is left out of the sanitized suite: a sanitizer finds a memory or UB error on a path,
# not at its millionth instance (tests/CMakeLists.txt), and the sanitized suite runs the same
# extension with 300 instances here (`equivalent`) and renders 100000 instances of nodes within
# a --max-memory budget (tripla_hostile3_memory_07_many_nodes); the GCC suite runs it.
if(TRIPLA_SANITIZE)
    set(_gpu_instancing_allowance 320)
    set(_gpu_instancing_items equivalent webp)
else()
    set(_gpu_instancing_allowance 160)
    set(_gpu_instancing_items million equivalent webp)
endif()
foreach(_item IN LISTS _gpu_instancing_items)
    add_test(NAME tripla_gpu_instancing_${_item}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gpu_instancing_test.sh ${_item} $<TARGET_FILE:tripla>
                     ${PROJECT_SOURCE_DIR}/scenes ${_gpu_instancing_allowance})
endforeach()
if(NOT TRIPLA_SANITIZE)
    set_tests_properties(tripla_gpu_instancing_million PROPERTIES LABELS "slow;regression" TIMEOUT 300)
endif()
set_tests_properties(tripla_gpu_instancing_equivalent tripla_gpu_instancing_webp PROPERTIES
                     LABELS "quick;regression" TIMEOUT 120)
