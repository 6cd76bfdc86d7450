# The tools' command-line rule: a bad command line is one line and exit 2 (cli/parse_command_line.h).
add_library(tripla_tool_cli INTERFACE)
target_include_directories(tripla_tool_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(tripla_tool_cli INTERFACE CLI11::CLI11)
# image_diff is run by a shell test, so it is always built at the build's optimisation; the
# rest only when TRIPLA_BUILD_TOOLS (root CMakeLists.txt), or only checked when
# TRIPLA_TOOLS_SYNTAX_ONLY.
add_subdirectory(image_diff)
if(TRIPLA_BUILD_TOOLS)
    if(TRIPLA_TOOLS_SYNTAX_ONLY)
        # The check compiles each tool as one unit with -fsyntax-only: the front end's errors
        # and warnings, every template instantiated, no code. check_only.sh leaves the empty
        # object and executable files the rules name, and skips the link. GCC 12, user CPU
        # seconds of tripla_bench_rays' unity unit (loaded 2-core guest, e53d6db): 85.9 at -O0,
        # 18.2 with -fsyntax-only. At -O0 every source of a tool, compiled alone, parsed the
        # core's, CLI11's and nlohmann-json's headers again: one unit per tool parses them once.
        # The release and bench builds keep one object per source.
        add_compile_options(-fsyntax-only)
        set(CMAKE_UNITY_BUILD ON)
        set(CMAKE_UNITY_BUILD_BATCH_SIZE 0)
    endif()
    foreach(tool study_isect bench_rays gen_env sheen_albedo)
        add_subdirectory(${tool})
    endforeach()
    if(TRIPLA_TOOLS_SYNTAX_ONLY)
        set_target_properties(tripla_study tripla_bench_rays tripla_gen_env tripla_make_sheen_albedo_table
                              PROPERTIES RULE_LAUNCH_COMPILE "${CMAKE_CURRENT_SOURCE_DIR}/check_only.sh compile"
                                         RULE_LAUNCH_LINK "${CMAKE_CURRENT_SOURCE_DIR}/check_only.sh link")
    endif()
endif()
