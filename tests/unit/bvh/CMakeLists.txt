tripla_add_tests(tripla_tests_bvh LABEL quick TIMEOUT 60 SOURCES
    build_sah_test.cpp
    presplit_test.cpp
    spatial_split_test.cpp
    leaf_records_test.cpp
    traverse_test.cpp
    wide_bvh_simd_test.cpp
    stream_traversal_test.cpp)
target_link_libraries(tripla_tests_bvh PRIVATE TBB::tbb)
target_compile_definitions(tripla_tests_bvh PRIVATE TRIPLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
