target_sources(tripla_core PRIVATE
    render_options.cpp
    camera_rays.cpp
    surface.cpp
    surface_attributes.cpp
    light_sampler.cpp
    light_sampler_lanes.cpp
    light_bounds.cpp
    light_bvh.cpp
    env_map_light.cpp
    render.cpp
    accel.cpp
    render_lambert.cpp
    render_gltf.cpp
    render_transmission.cpp
    integrator_choice.cpp
    render_plan.cpp
    phase_timer.cpp
    timing_report.cpp
    report_header.cpp
    machine_info.cpp)
target_link_libraries(tripla_core PRIVATE nlohmann_json::nlohmann_json TBB::tbb)

# The build's provenance (render/machine_info.h): flags as configured, git revision stamped at
# every build by a script that rewrites build_info.cpp only when it changes.
string(TOUPPER "${CMAKE_BUILD_TYPE}" _tripla_config)
set_source_files_properties(machine_info.cpp TARGET_DIRECTORY tripla_core PROPERTIES COMPILE_DEFINITIONS
    "TRIPLA_BUILD_FLAGS=\"${CMAKE_BUILD_TYPE} ${CMAKE_CXX_FLAGS_${_tripla_config}} -march=${TRIPLA_ARCH} -ffp-contract=off\"")
set(_tripla_build_info ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp)
add_custom_target(tripla_build_info
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${_tripla_build_info}
            -P ${PROJECT_SOURCE_DIR}/cmake/write_build_info.cmake
    BYPRODUCTS ${_tripla_build_info}
    COMMENT "Stamping the git revision"
    VERBATIM)
target_sources(tripla_core PRIVATE ${_tripla_build_info})
add_dependencies(tripla_core tripla_build_info)
