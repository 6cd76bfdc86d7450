tripla_add_tests(tripla_tests_math LABEL quick TIMEOUT 60 SOURCES float_bits_test.cpp error_bounds_test.cpp affine3f_test.cpp)
