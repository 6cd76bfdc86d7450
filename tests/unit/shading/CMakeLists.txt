tripla_add_tests(tripla_tests_shading LABEL quick TIMEOUT 60 SANITIZED_COST 28
    SOURCES
    frame_test.cpp
    lambert_lanes_test.cpp
    gltf_base_lanes_test.cpp
    ggx_test.cpp
    bsdf_gltf_test.cpp
    bsdf_layers_test.cpp
    dielectric_test.cpp
    normal_mapping_test.cpp)
# Not sanitized (tests/CMakeLists.txt): a sweep of the BSDF code that tripla_tests_shading runs
# under the sanitizers, at many more samples.
tripla_add_tests(tripla_tests_shading_slow LABEL slow TIMEOUT 600 NOT_SANITIZED SOURCES
    bsdf_furnace_sweep_test.cpp)
