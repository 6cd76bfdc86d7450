target_sources(tripla_core PRIVATE bsdf_gltf.cpp bsdf_transmission.cpp dielectric.cpp dielectric_lanes.cpp gltf_base_lanes.cpp sheen.cpp)
