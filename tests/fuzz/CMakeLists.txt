# libFuzzer targets (tests/fuzz/README.md): the glTF loader (tests/unit/scene/fuzz_gltf.cpp),
# merge's EXR part reader and the command-line parser. Built only with clang and
# -DTRIPLA_FUZZ=ON; each gets a ctest run of TRIPLA_FUZZ_SECONDS under the label `fuzz`,
# seeded from tests/fuzz/corpus/<target>.
if(NOT TRIPLA_FUZZ)
    return()
endif()
# 15 s: a run of the test suite's search, not a fuzzing round (those last 20 minutes and more,
# README.md here). From the committed seeds alone, 15 s reach 95-98 % of the edges that 30 s
# reach (gltf 7687 of 7820, exr_part 1055 of 1111, cli 2841 of 2927, exr 1547 of 1584;
# tests/fuzz/README.md, "CI"); the four runs were a tenth of CI's time at 30 s each.
set(TRIPLA_FUZZ_SECONDS 15 CACHE STRING "Length of each fuzz target's ctest run, in seconds")

add_executable(tripla_fuzz_gltf ${PROJECT_SOURCE_DIR}/tests/unit/scene/fuzz_gltf.cpp
                                ${PROJECT_SOURCE_DIR}/tests/unit/scene/lsan_suppressions.cpp)
add_executable(tripla_fuzz_exr_part fuzz_exr_part.cpp)
# Every EXR reader (merge's parts, --env) under a --max-memory of TRIPLA_FUZZ_BUDGET_MB; its
# runs take -rss_limit_mb of the budget plus the sanitized allowance (tests/hostile/memory.cmake).
set(TRIPLA_FUZZ_BUDGET_MB 64 CACHE STRING "--max-memory of tripla_fuzz_exr's runs (MiB)")
if(NOT DEFINED TRIPLA_MEMORY_ALLOWANCE_SANITIZED_MB)
    set(TRIPLA_MEMORY_ALLOWANCE_SANITIZED_MB 320)
endif()
math(EXPR _rss_limit_exr "${TRIPLA_FUZZ_BUDGET_MB} + ${TRIPLA_MEMORY_ALLOWANCE_SANITIZED_MB}")
add_executable(tripla_fuzz_exr fuzz_exr.cpp)
target_compile_definitions(tripla_fuzz_exr PRIVATE TRIPLA_FUZZ_BUDGET_MB=${TRIPLA_FUZZ_BUDGET_MB})
# parse_cli and --env's reader: tripla's own objects (app/CMakeLists.txt, tripla_cli, which
# carries libFuzzer's coverage in this build).
add_executable(tripla_fuzz_cli fuzz_cli.cpp)
target_link_libraries(tripla_fuzz_cli PRIVATE tripla_cli)
foreach(target tripla_fuzz_gltf tripla_fuzz_exr_part tripla_fuzz_exr tripla_fuzz_cli)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${target} PRIVATE tripla_core tripla_warnings)
endforeach()
# Seeds: the committed corpus, plus for the loader the shipped scenes and, when the Debian
# package is installed, assimp's glTF 2 fixtures (read in place, not copied).
set(_seeds_gltf ${CMAKE_CURRENT_SOURCE_DIR}/corpus/gltf ${PROJECT_SOURCE_DIR}/scenes)
if(EXISTS /usr/share/assimp/models/glTF2)
    list(APPEND _seeds_gltf /usr/share/assimp/models/glTF2)
endif()
set(_seeds_exr_part ${CMAKE_CURRENT_SOURCE_DIR}/corpus/exr_part)
set(_seeds_cli ${CMAKE_CURRENT_SOURCE_DIR}/corpus/cli)
set(_seeds_exr ${CMAKE_CURRENT_SOURCE_DIR}/corpus/exr ${CMAKE_CURRENT_SOURCE_DIR}/corpus/exr_part)
set(_rss_limit_gltf 4096)
set(_rss_limit_exr_part 4096)
set(_rss_limit_cli 4096)
# In CI (the sanitize workflow) these must fail only for a real finding, never from the
# machine's speed or luck: -seed=1 makes the sequence of mutations the same on every run (a
# run only goes further on a faster machine), and -timeout=60 (s per input) is far above the
# slowest input seen in the recorded hour (tests/fuzz/README.md), so a loaded CI machine does
# not turn a slow input into a "timeout" crash; a real hang still is one.
foreach(name gltf exr_part exr cli)
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/corpus-${name})
    add_test(NAME tripla_fuzz_${name}
             COMMAND tripla_fuzz_${name} -max_total_time=${TRIPLA_FUZZ_SECONDS} -seed=1 -timeout=60 -rss_limit_mb=${_rss_limit_${name}} -close_fd_mask=3
                     -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/crash-${name}-
                     ${CMAKE_CURRENT_BINARY_DIR}/corpus-${name} ${_seeds_${name}})
    # COST: ctest -j2 starts these first. They last their time whatever else runs, so started
    # last they would leave one core idle for the third one's run.
    set_tests_properties(tripla_fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 300 COST 1000)
endforeach()
# ASan's quarantine holds up to 256 MiB of freed blocks by default, resident: over many
# inputs it alone would exceed tripla_fuzz_exr's RSS limit (a 90 s run reached 471 MB, of
# which 249 MB quarantined and 117 MB live). 32 MiB keeps use-after-free detection for
# recent frees and the limit about the budget and the allowance (120 s: peak 316 MB).
set_tests_properties(tripla_fuzz_exr PROPERTIES
    ENVIRONMENT "ASAN_OPTIONS=intercept_tls_get_addr=0:quarantine_size_mb=32")
