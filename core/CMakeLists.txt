# tripla_core: the one library target. Each area adds its own sources in its own
# CMakeLists.txt so that areas can grow independently.
add_library(tripla_core STATIC)
add_library(tripla::core ALIAS tripla_core)
target_include_directories(tripla_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tripla_core
    PUBLIC tripla_fp
    PRIVATE tripla_warnings)

foreach(area io math color geom bvh scene sampling shading render split image)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
        add_subdirectory(${area})
    endif()
endforeach()

# The loader, the render's set-up and the image files compile as one unit per area: their
# sources are small and each parses the same heavy headers (tinygltf with nlohmann-json,
# TBB, OpenEXR), which was most of their compile time (docs/performance.md, "Build and test
# time"). render.cpp, which instantiates the render loop for every record and BSDF, stays
# alone so that it compiles beside the rest. CMake compiles a source that has options or
# definitions of its own outside its group (machine_info.cpp; in a fuzz build, every
# instrumented input source, below), so those keep exactly their flags.
option(TRIPLA_CORE_UNITY "Compile the loader, the render's set-up and the image files as one unit per area" ON)
if(TRIPLA_CORE_UNITY)
    set_target_properties(tripla_core PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
    get_target_property(_core_sources tripla_core SOURCES)
    foreach(source IN LISTS _core_sources)
        # Only sources of the tree: the generated build_info.cpp changes at every commit.
        file(RELATIVE_PATH _relative ${CMAKE_CURRENT_SOURCE_DIR} ${source})
        if(_relative MATCHES "^(scene|render|image)/[^/]+\\.cpp$" AND NOT _relative STREQUAL "render/render.cpp")
            set_property(SOURCE ${source} PROPERTY UNITY_GROUP ${CMAKE_MATCH_1})
        endif()
    endforeach()
endif()

# TRIPLA_FUZZ (root CMakeLists.txt): libFuzzer's coverage instrumentation only on the areas
# that read untrusted input, io/ (bounded file reads), scene/ (glTF, buffers, textures),
# image/ (EXR, the OpenImageIO module) and split/ (merge's parts), which is what the fuzz
# targets explore. The rest
# (BVH, intersection, shading, the integrator) runs without it: its comparison callbacks made
# the sanitized build's renders 1.5x slower (tests/fuzz/README.md, "CI"), and the fuzz targets
# never reach it.
if(TRIPLA_FUZZ)
    get_target_property(_core_sources tripla_core SOURCES)
    foreach(source IN LISTS _core_sources)
        # Not the film and the image metrics: per-sample and per-pixel arithmetic, no input.
        if(source MATCHES "/core/(io|scene|image|split)/" AND
           NOT source MATCHES "/(film|image_metrics|box_downsample)\\.cpp$")
            set_property(SOURCE ${source} APPEND PROPERTY COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
        endif()
    endforeach()
    target_compile_options(tripla_oiio PRIVATE -fsanitize=fuzzer-no-link)
endif()
