tripla_add_tests(tripla_tests_scene LABEL quick TIMEOUT 60 SOURCES
    accessor_reader_test.cpp
    assimp_models_test.cpp
    bounds_test.cpp
    gltf_extensions_test.cpp
    gltf_load_test.cpp
    hostile_input_test.cpp
    light_units_test.cpp
    lsan_suppressions.cpp
    scenes_test.cpp
    tangents_test.cpp
    gltf_normal_transmission_test.cpp
    gltf_layers_test.cpp
    texture_test.cpp
    transform_test.cpp)
target_link_libraries(tripla_tests_scene PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(tripla_tests_scene PRIVATE TRIPLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Fuzz target of the loader (tests/unit/scene/fuzz_gltf.cpp says how to run it): the
# libFuzzer build is tests/fuzz/CMakeLists.txt's; the replay/mutation driver builds with
# any compiler and runs under the sanitizers of the dev preset.
add_executable(tripla_fuzz_gltf_replay EXCLUDE_FROM_ALL fuzz_gltf.cpp lsan_suppressions.cpp)
target_compile_definitions(tripla_fuzz_gltf_replay PRIVATE TRIPLA_FUZZ_DRIVER)
target_link_libraries(tripla_fuzz_gltf_replay PRIVATE tripla_core tripla_warnings)
