# Not sanitized (tests/hard/CMakeLists.txt says why).
tripla_add_tests(tripla_tests_geom LABEL quick TIMEOUT 60 NOT_SANITIZED SOURCES
    tri_exact_test.cpp
    tri_planes_test.cpp
    triangle_geometry_test.cpp
    records_typed_test.cpp
    records_registry_test.cpp
    tri_planes_simd_test.cpp
    pack_simd_test.cpp
    spawn_test.cpp)
if(TARGET tripla_tests_geom)
    target_link_libraries(tripla_tests_geom PRIVATE tripla_hard_cases)
endif()
