# The generator of core/shading/sheen_albedo_table.h (its header says how to run it); built
# with the tools so it keeps compiling against shading/sheen.h.
add_executable(tripla_make_sheen_albedo_table make_sheen_albedo_table.cpp)
target_include_directories(tripla_make_sheen_albedo_table PRIVATE ${PROJECT_SOURCE_DIR}/core)
target_link_libraries(tripla_make_sheen_albedo_table PRIVATE tripla_warnings)
