# SIMD record forms and packs (core/geom/tri_*_simd.h) against their scalar records.
tripla_add_tests(tripla_tests_simd LABEL quick TIMEOUT 60 SOURCES
    pack_simd_test.cpp
    tri_planes_simd_test.cpp)

# The wide BVH (core/bvh/collapse_wide.h, traverse_wide.h) against brute force and the
# binary traversal.
tripla_add_tests(tripla_tests_simd_bvh LABEL quick TIMEOUT 60 SOURCES
    wide_bvh_simd_test.cpp)
target_link_libraries(tripla_tests_simd_bvh PRIVATE TBB::tbb)
