tripla_add_tests(tripla_tests_hard LABEL quick TIMEOUT 120 SOURCES
    shared_edge_test.cpp
    case_determinism_test.cpp
    pair_cases_test.cpp)
target_link_libraries(tripla_tests_hard PRIVATE tripla_hard_cases)
tripla_add_tests(tripla_tests_hard_robust LABEL quick TIMEOUT 120 SOURCES planes_robust_test.cpp)
target_link_libraries(tripla_tests_hard_robust PRIVATE tripla_hard_cases)
tripla_add_tests(tripla_tests_hard_local LABEL quick TIMEOUT 120 SOURCES planes_local_test.cpp)
target_link_libraries(tripla_tests_hard_local PRIVATE tripla_hard_cases)
target_compile_definitions(tripla_tests_hard_local PRIVATE TRIPLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(tripla_tests_hard_robust PRIVATE TRIPLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
tripla_add_tests(tripla_tests_hard_local_bvh LABEL quick TIMEOUT 120 SOURCES local_bvh_test.cpp)
target_link_libraries(tripla_tests_hard_local_bvh PRIVATE tripla_hard_cases)
tripla_add_tests(tripla_tests_hard_instances LABEL quick TIMEOUT 120 SOURCES instance_spawn_test.cpp)
