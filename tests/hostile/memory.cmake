# The memory group of the third hostile pass (tests/hostile/memory_test.sh): inputs that
# claim or build more than --max-memory, each run under /usr/bin/time -v, asserting the
# refusal and that the peak RSS stays within the budget plus the allowance below.
#
# The allowance: the peak RSS of tripla that no --max-memory estimate counts, its code and
# libraries. Measured with /usr/bin/time -v on the 2-core AMD EPYC guest (Debian 12, g++ 12,
# the `ci` build): `tripla --info scenes/cornell-box.gltf` 7.4 MB, a 16-pixel render of it
# 9.5 MB, `tripla merge` of one part 7.9 MB; 139 MB once the OpenImageIO module (about 260
# libraries) is loaded, for PNG/JPEG textures, a Radiance --env or --preview
# (scenes/blender/textured.glb, --env good.hdr, --preview p.png: 138-139 MB). Under the
# sanitize build (clang 14, ASan + UBSan) the same runs take 22-25 MB and 191-218 MB.
set(TRIPLA_MEMORY_ALLOWANCE_MB 160 CACHE STRING
    "Peak RSS beyond --max-memory allowed for tripla's code and libraries (MiB)")
set(TRIPLA_MEMORY_ALLOWANCE_SANITIZED_MB 320 CACHE STRING
    "The same allowance for the ASan + UBSan build (MiB)")
if(TRIPLA_SANITIZE)
    set(_memory_allowance ${TRIPLA_MEMORY_ALLOWANCE_SANITIZED_MB})
else()
    set(_memory_allowance ${TRIPLA_MEMORY_ALLOWANCE_MB})
endif()
# One entry per item, and `rule`: the project's scenes under the default budget and two
# renders at 64 MiB (its glTF files with textures load the OpenImageIO module: about 25 s).
foreach(_item 05_exr_header_claims 06_json_values 07_many_nodes 08_draco_header_claims
              rule_legitimate_scenes)
    string(REGEX REPLACE "_.*" "" _key ${_item})
    add_test(NAME tripla_hostile3_memory_${_item}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/memory_test.sh ${_key} $<TARGET_FILE:tripla>
                     ${PROJECT_SOURCE_DIR}/scenes ${_memory_allowance})
    if(_key STREQUAL "rule")
        set_tests_properties(tripla_hostile3_memory_${_item} PROPERTIES LABELS "slow;regression" TIMEOUT 300)
    else()
        set_tests_properties(tripla_hostile3_memory_${_item} PROPERTIES LABELS "quick;regression" TIMEOUT 120)
    endif()
endforeach()
