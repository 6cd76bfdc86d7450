target_sources(tripla_core PRIVATE bsdf_gltf.cpp bsdf_transmission.cpp dielectric.cpp sheen.cpp)
