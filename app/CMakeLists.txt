add_executable(tripla main.cpp)
target_link_libraries(tripla PRIVATE tripla_core tripla_warnings CLI11::CLI11)
