tripla_add_tests(tripla_tests_render LABEL quick TIMEOUT 120 SOURCES render_test.cpp light_sampler_test.cpp)
target_compile_definitions(tripla_tests_render PRIVATE TRIPLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
