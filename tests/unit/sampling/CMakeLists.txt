tripla_add_tests(tripla_tests_sampling LABEL quick TIMEOUT 60 SOURCES
    sampler_test.cpp
    sobol_lanes_test.cpp
    warp_lanes_test.cpp
    warp_test.cpp
    discrete_cdf_test.cpp
    distribution_2d_test.cpp
    spherical_triangle_test.cpp)
target_link_libraries(tripla_tests_sampling PRIVATE TBB::tbb)
