add_executable(tripla_image_diff main.cpp)
target_link_libraries(tripla_image_diff PRIVATE tripla_core tripla_warnings CLI11::CLI11)
