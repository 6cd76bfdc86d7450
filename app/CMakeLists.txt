# The command-line parser (parse_cli and --env's reader) is a library of its own, so that the
# fuzz target of the parser (tests/fuzz) links the objects tripla runs instead of compiling
# the two sources a second time (cli.cpp is one of the sanitized build's slowest sources).
add_library(tripla_cli STATIC cli.cpp env_option.cpp)
target_include_directories(tripla_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tripla_cli PUBLIC tripla_core CLI11::CLI11 PRIVATE tripla_warnings)
target_compile_definitions(tripla_cli PRIVATE TRIPLA_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
if(TRIPLA_FUZZ)
    # libFuzzer's coverage on the parser, as on the core's input readers (core/CMakeLists.txt).
    target_compile_options(tripla_cli PRIVATE -fsanitize=fuzzer-no-link)
endif()

add_executable(tripla main.cpp input_files.cpp merge_command.cpp output.cpp progress.cpp signals.cpp)
target_link_libraries(tripla PRIVATE tripla_cli tripla_warnings)  # tripla_cli brings the core and CLI11
# The --exposure check of the finished image (app/exposure_check.h), in a file of its own.
target_sources(tripla PRIVATE exposure_check.cpp)
