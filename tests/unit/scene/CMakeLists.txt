tripla_add_tests(tripla_tests_scene LABEL quick TIMEOUT 60 SOURCES
    accessor_reader_test.cpp
    assimp_models_test.cpp
    bounds_test.cpp
    cli_test.cpp
    gltf_load_test.cpp
    scenes_test.cpp
    texture_test.cpp
    transform_test.cpp)
target_link_libraries(tripla_tests_scene PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(tripla_tests_scene PRIVATE
    TRIPLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TRIPLA_APP="$<TARGET_FILE:tripla>")
add_dependencies(tripla_tests_scene tripla)
