add_library(tripla_hard_cases STATIC pair_cases.cpp mesh_cases.cpp)
target_include_directories(tripla_hard_cases PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tripla_hard_cases PUBLIC tripla_core tripla_test_support
                                        PRIVATE tripla_warnings)
# Only the GCC suites and the study use the cases: the sanitized build does not compile them.
if(TRIPLA_TESTS_PER_EXECUTABLE)
    set_target_properties(tripla_hard_cases PROPERTIES EXCLUDE_FROM_ALL ON)
endif()
