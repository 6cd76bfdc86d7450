add_executable(tripla_study study_main.cpp study_speed.cpp study_accuracy.cpp study_report.cpp)
target_link_libraries(tripla_study PRIVATE tripla_core tripla_hard_cases tripla_warnings
                                           tripla_tool_cli nlohmann_json::nlohmann_json TBB::tbb)
target_compile_definitions(tripla_study PRIVATE TRIPLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
