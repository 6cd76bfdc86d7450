tripla_add_tests(tripla_tests_scene LABEL quick TIMEOUT 60 SOURCES
    accessor_reader_test.cpp
    assimp_models_test.cpp
    bounds_test.cpp
    gltf_extensions_test.cpp
    gltf_gpu_instancing_test.cpp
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

# KHR_mesh_quantization, EXT_meshopt_compression and KHR_draco_mesh_compression on the
# committed optimiser outputs in scenes/packed (tools/gen_scenes/packed.sh); meshoptimizer
# also encodes the streams the filter tests decode.
tripla_add_tests(tripla_tests_gltf_compression LABEL quick TIMEOUT 60 SOURCES gltf_compression_test.cpp)
target_link_libraries(tripla_tests_gltf_compression PRIVATE nlohmann_json::nlohmann_json meshoptimizer::meshoptimizer)
target_compile_definitions(tripla_tests_gltf_compression PRIVATE TRIPLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# ... and each renders what its original renders, within a quarter of the original's
# seed-to-seed noise (packed_image_test.sh says why not bit-identical).
add_test(NAME tripla_packed_scenes_render_as_originals
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/packed_image_test.sh $<TARGET_FILE:tripla>
                 $<TARGET_FILE:tripla_image_diff> ${PROJECT_SOURCE_DIR}/scenes)
set_tests_properties(tripla_packed_scenes_render_as_originals PROPERTIES LABELS "quick;regression" TIMEOUT 120)
