target_sources(tripla_core PRIVATE
    triangle_geometry.cpp
    tri_planes.cpp
    tri_projection.cpp
    tri_vertices.cpp
    tri_exact.cpp
    tri_planes_simd.cpp tri_projection_simd.cpp)
target_link_libraries(tripla_core PRIVATE PkgConfig::GMPXX PkgConfig::MPFR)
target_sources(tripla_core PRIVATE tri_planes_local.cpp)
