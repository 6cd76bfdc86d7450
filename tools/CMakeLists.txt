# image_diff is run by a shell test, so it is always built at the build's optimisation; the
# rest only when TRIPLA_BUILD_TOOLS (root CMakeLists.txt), with TRIPLA_TOOLS_COMPILE_OPTIONS.
add_subdirectory(image_diff)
if(TRIPLA_BUILD_TOOLS)
    add_compile_options(${TRIPLA_TOOLS_COMPILE_OPTIONS})
    foreach(tool study_isect bench_rays gen_env sheen_albedo)
        add_subdirectory(${tool})
    endforeach()
endif()
