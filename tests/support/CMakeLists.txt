add_library(tripla_test_support STATIC random_geometry.cpp)
target_include_directories(tripla_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(tripla_test_support PUBLIC tripla_core PRIVATE tripla_warnings)
