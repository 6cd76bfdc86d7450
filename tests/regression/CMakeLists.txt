# Image regression tests (label regression) and whole-render statistics (label slow), plus
# tripla_regression_refs, which writes the references and measures the noise their
# thresholds come from (README.md here; tools/make_refs.sh runs it).
add_library(tripla_regression_support STATIC regression_case.cpp)
target_include_directories(tripla_regression_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tripla_regression_support PUBLIC tripla_core PRIVATE tripla_warnings)
target_compile_definitions(tripla_regression_support PRIVATE TRIPLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The two tools here (reference writer, Blender comparison) are not run by the tests, so they
# follow TRIPLA_BUILD_TOOLS (root CMakeLists.txt). Unlike the benchmarks they keep the tests'
# optimisation in a tools check: they are cheap to compile, and the regression and Blender
# documents measure noise with the `ci` build's copies.
if(TRIPLA_BUILD_TOOLS)
    add_executable(tripla_regression_refs make_refs.cpp)
    target_link_libraries(tripla_regression_refs PRIVATE tripla_regression_support tripla_warnings
                                                         CLI11::CLI11)
endif()
target_sources(tripla_regression_support PRIVATE scene_edit.cpp)

# Each TEST is its own process under ctest, so every test renders what it needs; the
# slowest (materials at 256 spp) takes a few seconds on 2 cores.
# Sanitized (tests/CMakeLists.txt): every case once with the default record and with the
# projection record; the other records, seeds and biased renders take the same paths.
tripla_add_tests(tripla_tests_regression LABEL regression TIMEOUT 300
    SANITIZED_SUBSET "Cases/ImageRegression.MatchesItsReference/*_planes:Cases/ImageRegression.MatchesItsReference/*_projection"
    SANITIZED_COST 24
    SOURCES regression_test.cpp)
target_link_libraries(tripla_tests_regression PRIVATE tripla_regression_support)

# Sanitized: every case moved 1e4 times its size away, with the default and the local-origin
# record (the one made for far scenes); the rest is the same paths at more samples.
tripla_add_tests(tripla_tests_render_statistics LABEL slow TIMEOUT 300
    SANITIZED_SUBSET "Cases/FarFromOrigin.ImageUnchanged/*_1e4_planes:Cases/FarFromOrigin.ImageUnchanged/*_1e4_planes_local"
    SANITIZED_COST 32
    SOURCES statistics_test.cpp)
target_link_libraries(tripla_tests_render_statistics PRIVATE tripla_regression_support nlohmann_json::nlohmann_json)
# The furnace with flat facets is written from the source tree's scenes/furnace.gltf.
target_compile_definitions(tripla_tests_render_statistics PRIVATE TRIPLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Blender's exports against Cycles (blender_case.h; README.md, "Blender scenes"). The files
# are committed: no Blender is needed to build or run these.
target_sources(tripla_regression_support PRIVATE blender_case.cpp)
if(TRIPLA_BUILD_TOOLS)
    add_executable(tripla_blender_match blender_match.cpp)
    target_link_libraries(tripla_blender_match PRIVATE tripla_regression_support tripla_warnings CLI11::CLI11)
endif()
# Sanitized: every export loaded and rendered once under each shading convention, and the
# instancing check; not the textured scene's other two light-unit exports (the same render
# code; the units are the loader's, which tripla_tests_scene runs sanitized) nor the
# textured and vertex-coloured cases again under Cycles' convention (its code runs in the
# product, duplicates and glass cases); the bias checks render the same exports again with
# one thing changed.
tripla_add_tests(tripla_tests_blender LABEL regression TIMEOUT 300
    SANITIZED_SUBSET "Exports/BlenderScenes.MatchCycles/*:BlenderInstancing.*:-Exports/BlenderScenes.MatchCycles/textured_unitless:Exports/BlenderScenes.MatchCycles/textured_raw:Exports/BlenderScenes.MatchCycles/textured_cycles:Exports/BlenderScenes.MatchCycles/vertex_colours_cycles"
    SANITIZED_COST 32
    SOURCES blender_test.cpp)
target_link_libraries(tripla_tests_blender PRIVATE tripla_regression_support)
