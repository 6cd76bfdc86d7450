# The tools' command-line rule: a bad command line is one line and exit 2 (cli/parse_command_line.h).
add_library(tripla_tool_cli INTERFACE)
target_include_directories(tripla_tool_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(tripla_tool_cli INTERFACE CLI11::CLI11)
# image_diff is run by a shell test, so it is always built at the build's optimisation; the
# rest only when TRIPLA_BUILD_TOOLS (root CMakeLists.txt), with TRIPLA_TOOLS_COMPILE_OPTIONS.
add_subdirectory(image_diff)
if(TRIPLA_BUILD_TOOLS)
    add_compile_options(${TRIPLA_TOOLS_COMPILE_OPTIONS})
    foreach(tool study_isect bench_rays gen_env sheen_albedo)
        add_subdirectory(${tool})
    endforeach()
endif()
