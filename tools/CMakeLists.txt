# The tools' command-line rule: a bad command line is one line and exit 2 (cli/parse_command_line.h).
add_library(tripla_tool_cli INTERFACE)
target_include_directories(tripla_tool_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(tripla_tool_cli INTERFACE CLI11::CLI11)
# image_diff is run by a shell test, so it is always built at the build's optimisation; the
# rest only when TRIPLA_BUILD_TOOLS (root CMakeLists.txt), with TRIPLA_TOOLS_COMPILE_OPTIONS.
add_subdirectory(image_diff)
if(TRIPLA_BUILD_TOOLS)
    add_compile_options(${TRIPLA_TOOLS_COMPILE_OPTIONS})
    # The -O0 check (TRIPLA_TOOLS_CHECK) compiles each tool as one unit: at -O0 every source
    # parsed the core's, CLI11's and nlohmann-json's headers and emitted its own copy of every
    # inline function and template it used. GCC 12 -O0, user + sys CPU seconds of the
    # compiles (loaded 2-core guest, b60068c): tripla_study 25.6 as four units, 14.1 as one;
    # tripla_bench_rays 90.3 as ten (main.cpp 55.2), 59.7 as one unit of nine and
    # embree_topology.cpp (1.8). The release and bench builds keep one object per source.
    if(TRIPLA_TOOLS_COMPILE_OPTIONS)
        set(CMAKE_UNITY_BUILD ON)
        set(CMAKE_UNITY_BUILD_BATCH_SIZE 0)
    endif()
    foreach(tool study_isect bench_rays gen_env sheen_albedo)
        add_subdirectory(${tool})
    endforeach()
endif()
