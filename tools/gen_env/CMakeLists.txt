add_executable(tripla_gen_env main.cpp)
target_link_libraries(tripla_gen_env PRIVATE tripla_core tripla_warnings CLI11::CLI11)
