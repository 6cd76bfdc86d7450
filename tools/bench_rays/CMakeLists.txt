add_executable(tripla_bench_rays main.cpp bench_scene.cpp hit_agreement.cpp tracers.cpp run_instances.cpp
                                 ray_io.cpp ray_gen.cpp leaf_order.cpp)
target_link_libraries(tripla_bench_rays PRIVATE tripla_core tripla_warnings TBB::tbb
                                                nlohmann_json::nlohmann_json tripla_tool_cli)
if(embree_FOUND)
    target_sources(tripla_bench_rays PRIVATE embree_tracer.cpp embree_topology.cpp)
    # Outside the -O0 check's unity unit (tools/CMakeLists.txt): its file-local class Layout
    # would be ambiguous there with record_bench.h's tripla::bench::Layout.
    set_source_files_properties(embree_topology.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
    target_link_libraries(tripla_bench_rays PRIVATE embree)
    target_compile_definitions(tripla_bench_rays PRIVATE TRIPLA_HAVE_EMBREE=1)
endif()
