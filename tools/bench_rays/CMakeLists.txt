add_executable(tripla_bench_rays main.cpp ray_io.cpp ray_gen.cpp)
target_link_libraries(tripla_bench_rays PRIVATE tripla_core tripla_warnings TBB::tbb
                                                nlohmann_json::nlohmann_json CLI11::CLI11)
# Compiler flags as the report prints them (STYLE sec. 8: name the flags).
string(TOUPPER "${CMAKE_BUILD_TYPE}" _bench_config)
target_compile_definitions(tripla_bench_rays PRIVATE
    TRIPLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TRIPLA_BUILD_FLAGS="${CMAKE_BUILD_TYPE} ${CMAKE_CXX_FLAGS_${_bench_config}} -march=${TRIPLA_ARCH} -ffp-contract=off")
if(embree_FOUND)
    target_sources(tripla_bench_rays PRIVATE embree_tracer.cpp)
    target_link_libraries(tripla_bench_rays PRIVATE embree)
    target_compile_definitions(tripla_bench_rays PRIVATE TRIPLA_HAVE_EMBREE=1)
endif()
