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
