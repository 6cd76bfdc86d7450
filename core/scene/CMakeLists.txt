target_sources(tripla_core PRIVATE
    accessor_reader.cpp
    camera.cpp
    draco_stream_claims.cpp
    environment_map.cpp
    scene_summary.cpp
    gltf_accessors.cpp
    gltf_extension_check.cpp
    gltf_files.cpp
    gltf_gpu_instancing.cpp
    gltf_instancing.cpp
    gltf_json_check.cpp
    gltf_load.cpp
    gltf_materials.cpp
    gltf_mesh_compression.cpp
    gltf_material_extensions.cpp
    gltf_nodes.cpp
    gltf_primitives.cpp
    gltf_tangents.cpp
    gltf_vertex_extras.cpp
    light_units.cpp
    scene_hash.cpp
    shading_convention.cpp
    tangents.cpp
    texture.cpp
    texture_mapping.cpp)

# Debian 12's OpenImageIOTargets.cmake lists /usr/include/opencv4 among the include
# directories of OpenImageIO::OpenImageIO, although libopenimageio-dev does not depend on
# libopencv-dev; CMake refuses a non-existent include path, so it is filtered out here.
get_target_property(_oiio_includes OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
set(_oiio_existing "")
foreach(_dir IN LISTS _oiio_includes)
    if(EXISTS "${_dir}")
        list(APPEND _oiio_existing "${_dir}")
    endif()
endforeach()
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${_oiio_existing}")

# PRIVATE: no public scene header includes tinygltf. Textures decode through the
# OpenImageIO module (core/image/CMakeLists.txt), so OpenImageIO is not linked here.
target_link_libraries(tripla_core PRIVATE TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json
    meshoptimizer::meshoptimizer draco::draco)
