target_sources(tripla_core PRIVATE bsdf_gltf.cpp)
