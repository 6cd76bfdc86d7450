target_sources(tripla_core PRIVATE film.cpp atomic_file.cpp exr_io.cpp exr_regions.cpp image_metrics.cpp
    box_downsample.cpp)
# PRIVATE: no public image header includes OpenImageIO. (core/scene/CMakeLists.txt, read
# first, already drops the non-existent include directory Debian's OpenImageIO target
# lists.)
target_link_libraries(tripla_core PRIVATE OpenImageIO::OpenImageIO)
