# Sanitized, the brute-force traversal checks run for the default record and Wald's
# projection (Traverse/0 and /4); the other records share their traversal template and
# differ in arithmetic only, which the `ci` workflow checks for every record (the sanitized
# regression and statistics suites render with planes, projection and planes-local).
tripla_add_tests(tripla_tests_bvh LABEL quick TIMEOUT 60
    SANITIZED_SUBSET "-Traverse/1.*:Traverse/2.*:Traverse/3.*:Traverse/5.*:Traverse/6.*:Traverse/7.*:Traverse/8.*"
    SANITIZED_COST 37
    SOURCES
    build_sah_test.cpp
    presplit_test.cpp
    spatial_split_test.cpp
    leaf_records_test.cpp
    traverse_test.cpp
    wide_bvh_simd_test.cpp
    stream_traversal_test.cpp)
target_link_libraries(tripla_tests_bvh PRIVATE TBB::tbb)
target_compile_definitions(tripla_tests_bvh PRIVATE TRIPLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
