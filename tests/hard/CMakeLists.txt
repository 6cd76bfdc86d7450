tripla_add_tests(tripla_tests_hard LABEL quick TIMEOUT 120 SOURCES
    shared_edge_test.cpp
    pair_cases_test.cpp)
target_link_libraries(tripla_tests_hard PRIVATE tripla_hard_cases)
