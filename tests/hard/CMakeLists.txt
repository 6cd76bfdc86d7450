# The hard numerical cases are arithmetic on fixed arrays: the `ci` workflow runs them all
# (GCC, asserts on), and the sanitized build leaves them out (NOT_SANITIZED, tests/CMakeLists.txt):
# the records and traversals they check run sanitized in every render of the other suites.
tripla_add_tests(tripla_tests_hard LABEL quick TIMEOUT 120 NOT_SANITIZED SOURCES
    shared_edge_test.cpp
    pair_cases_test.cpp)
# The cases must be the same rays on every compiler (clang once drew them in another order),
# so their check runs in both builds.
tripla_add_tests(tripla_tests_hard_determinism LABEL quick TIMEOUT 120 SOURCES case_determinism_test.cpp)
tripla_add_tests(tripla_tests_hard_robust LABEL quick TIMEOUT 120 NOT_SANITIZED SOURCES planes_robust_test.cpp)
tripla_add_tests(tripla_tests_hard_local LABEL quick TIMEOUT 120 NOT_SANITIZED SOURCES planes_local_test.cpp)
tripla_add_tests(tripla_tests_hard_local_bvh LABEL quick TIMEOUT 120 NOT_SANITIZED SOURCES local_bvh_test.cpp)
foreach(_hard tripla_tests_hard tripla_tests_hard_determinism tripla_tests_hard_robust tripla_tests_hard_local tripla_tests_hard_local_bvh)
    if(TARGET ${_hard})
        target_link_libraries(${_hard} PRIVATE tripla_hard_cases)
    endif()
endforeach()
if(TARGET tripla_tests_hard_local)
    target_compile_definitions(tripla_tests_hard_local PRIVATE TRIPLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_compile_definitions(tripla_tests_hard_robust PRIVATE TRIPLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
tripla_add_tests(tripla_tests_hard_instances LABEL quick TIMEOUT 120 SOURCES instance_spawn_test.cpp)
