# tripla_core: the one library target. Each area adds its own sources in its own
# CMakeLists.txt so that areas can grow independently.
add_library(tripla_core STATIC)
add_library(tripla::core ALIAS tripla_core)
target_include_directories(tripla_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tripla_core
    PUBLIC tripla_fp
    PRIVATE tripla_warnings)

foreach(area math geom bvh scene sampling shading render split image)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
        add_subdirectory(${area})
    endif()
endforeach()
