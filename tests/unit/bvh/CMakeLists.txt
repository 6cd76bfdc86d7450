# Sanitized, the traversal's typed tests walk the default record and Wald's projection only
# (test::TraversedRecordTypes, support/record_types.h): the other records share their
# traversal templates and differ in arithmetic only, which the `ci` workflow checks for every
# record (the sanitized regression and statistics suites render with planes, projection and
# planes-local).
tripla_add_tests(tripla_tests_bvh LABEL quick TIMEOUT 60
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
