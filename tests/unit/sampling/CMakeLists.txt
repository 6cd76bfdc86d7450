tripla_add_tests(tripla_tests_sampling LABEL quick TIMEOUT 60 SOURCES
    sampler_test.cpp
    warp_test.cpp
    alias_table_test.cpp)
