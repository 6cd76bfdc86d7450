# SIMD record forms and packs (core/geom/tri_*_simd.h) against their scalar records.
tripla_add_tests(tripla_tests_simd LABEL quick TIMEOUT 60 SOURCES
    pack_simd_test.cpp
    tri_planes_simd_test.cpp)
