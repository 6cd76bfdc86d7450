target_sources(tripla_core PRIVATE
    render_options.cpp
    camera_rays.cpp
    surface.cpp
    light_sampler.cpp
    isect_dispatch.cpp
    timing_report.cpp
    machine_info.cpp
    scene_hash.cpp
    render_part.cpp
    merge_parts.cpp
    merged_report.cpp)
target_link_libraries(tripla_core PRIVATE nlohmann_json::nlohmann_json TBB::tbb)
