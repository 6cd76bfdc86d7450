add_library(tripla_hard_cases STATIC pair_cases.cpp mesh_cases.cpp)
target_include_directories(tripla_hard_cases PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tripla_hard_cases PUBLIC tripla_core tripla_test_support
                                        PRIVATE tripla_warnings)
