add_executable(tripla main.cpp cli.cpp env_option.cpp merge_command.cpp output.cpp progress.cpp signals.cpp)
target_link_libraries(tripla PRIVATE tripla_core tripla_warnings CLI11::CLI11)
target_compile_definitions(tripla PRIVATE TRIPLA_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
