# Image regression tests (label regression) and whole-render statistics (label slow), plus
# tripla_regression_refs, which writes the references and measures the noise their
# thresholds come from (README.md here; tools/make_refs.sh runs it).
add_library(tripla_regression_support STATIC regression_case.cpp)
target_include_directories(tripla_regression_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tripla_regression_support PUBLIC tripla_core PRIVATE tripla_warnings)
target_compile_definitions(tripla_regression_support PRIVATE TRIPLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The two tools here (reference writer, Blender comparison) are not run by the tests, so the
# `tests` scope (root CMakeLists.txt) leaves them out.
if(TRIPLA_TEST_SCOPE STREQUAL "all")
    add_executable(tripla_regression_refs make_refs.cpp)
    target_link_libraries(tripla_regression_refs PRIVATE tripla_regression_support tripla_warnings
                                                         CLI11::CLI11)
endif()
target_sources(tripla_regression_support PRIVATE scene_edit.cpp)

# Each TEST is its own process under ctest, so every test renders what it needs; the
# slowest (materials at 256 spp) takes a few seconds on 2 cores.
tripla_add_tests(tripla_tests_regression LABEL regression TIMEOUT 300 SOURCES regression_test.cpp)
target_link_libraries(tripla_tests_regression PRIVATE tripla_regression_support)

tripla_add_tests(tripla_tests_render_statistics LABEL slow TIMEOUT 300 SOURCES statistics_test.cpp)
target_link_libraries(tripla_tests_render_statistics PRIVATE tripla_regression_support)

# Blender's exports against Cycles (blender_case.h; README.md, "Blender scenes"). The files
# are committed: no Blender is needed to build or run these.
target_sources(tripla_regression_support PRIVATE blender_case.cpp)
if(TRIPLA_TEST_SCOPE STREQUAL "all")
    add_executable(tripla_blender_match blender_match.cpp)
    target_link_libraries(tripla_blender_match PRIVATE tripla_regression_support tripla_warnings CLI11::CLI11)
endif()
tripla_add_tests(tripla_tests_blender LABEL regression TIMEOUT 300 SOURCES blender_test.cpp)
target_link_libraries(tripla_tests_blender PRIVATE tripla_regression_support)
