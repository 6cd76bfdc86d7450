target_sources(tripla_core PRIVATE film.cpp atomic_file.cpp exr_io.cpp exr_regions.cpp image_metrics.cpp
    box_downsample.cpp exr_header_scan.cpp exr_openexr.cpp oiio_module.cpp)
# The --preview encoder (PNG, JPEG, TIFF through the module), in a file of its own.
target_sources(tripla_core PRIVATE preview.cpp)
# OpenEXR directly for EXR (9 shared libraries); PRIVATE: no public image header includes it.
find_package(OpenEXR CONFIG REQUIRED)
target_link_libraries(tripla_core PRIVATE OpenEXR::OpenEXR)

# OpenImageIO (~260 shared libraries, 0.4 s of start-up) lives only in this module, which
# tripla_core dlopen's on first use (image/oiio_module.h). No binary links OpenImageIO.
# core/scene/CMakeLists.txt, read first, drops the non-existent include directory Debian's
# OpenImageIO target lists.
add_library(tripla_oiio MODULE oiio_plugin.cpp)
target_include_directories(tripla_oiio PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(tripla_oiio PRIVATE OpenImageIO::OpenImageIO tripla_fp tripla_warnings)
set_target_properties(tripla_oiio PROPERTIES CXX_VISIBILITY_PRESET hidden
                                             LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
target_compile_definitions(tripla_core PRIVATE
    TRIPLA_OIIO_MODULE_PATH="$<TARGET_FILE:tripla_oiio>")
# Every binary that links tripla_core may load the module, so it is built first.
add_dependencies(tripla_core tripla_oiio)
