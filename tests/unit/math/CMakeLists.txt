tripla_add_tests(tripla_tests_math LABEL quick TIMEOUT 60 SOURCES float_bits_test.cpp error_bounds_test.cpp affine3f_test.cpp
    poly_sincos_quarter_test.cpp poly_trig_test.cpp)
# RoundToFloat.SurvivesReuseAsDouble guards round_to_float against GCC 12's -O3 SLP miscompile
# (docs/numerics.md, fact 2) and can fail only when its file is compiled at -O3: with the
# barrier taken out it failed at -O3 and passed at -O2 (checked by hand, GCC 12.2). So this
# file keeps the shipped level, not the tests' -O2 (tests/CMakeLists.txt).
set_source_files_properties(float_bits_test.cpp PROPERTIES COMPILE_OPTIONS $<$<CONFIG:Release>:-O3>
                                                     SKIP_UNITY_BUILD_INCLUSION ON)
