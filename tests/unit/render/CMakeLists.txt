tripla_add_tests(tripla_tests_render LABEL quick TIMEOUT 120 SOURCES render_test.cpp render_plan_test.cpp
    light_sampler_test.cpp light_bvh_test.cpp spherical_light_test.cpp quad_light_test.cpp env_map_light_test.cpp env_render_test.cpp
    alpha_blend_test.cpp normal_map_render_test.cpp phase_timer_test.cpp coated_emission_test.cpp
    batched_render_test.cpp russian_roulette_test.cpp surface_lanes_test.cpp light_lanes_test.cpp)
target_compile_definitions(tripla_tests_render PRIVATE TRIPLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
tripla_add_tests(tripla_tests_split LABEL quick TIMEOUT 120 SOURCES split_merge_test.cpp)
target_compile_definitions(tripla_tests_split PRIVATE TRIPLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(tripla_tests_split PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(tripla_tests_render PRIVATE nlohmann_json::nlohmann_json)
tripla_add_tests(tripla_tests_instancing LABEL quick TIMEOUT 120 SOURCES instancing_test.cpp)
target_compile_definitions(tripla_tests_instancing PRIVATE TRIPLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(tripla_tests_instancing PRIVATE nlohmann_json::nlohmann_json)
