# One test executable per area so that areas build and run independently; every TEST is its
# own ctest entry (gtest_discover_tests) with a label and a timeout.
include(GoogleTest)

# tripla_add_tests(<name> LABEL <quick|slow|regression> TIMEOUT <s> SOURCES <files...>)
function(tripla_add_tests name)
    cmake_parse_arguments(arg "" "LABEL;TIMEOUT" "SOURCES" ${ARGN})
    add_executable(${name} ${arg_SOURCES})
    target_link_libraries(${name} PRIVATE tripla_core tripla_test_support tripla_warnings
                                          GTest::gtest GTest::gtest_main)
    gtest_discover_tests(${name}
        PROPERTIES LABELS ${arg_LABEL} TIMEOUT ${arg_TIMEOUT}
        DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(hard)
foreach(area math geom bvh scene sampling shading render image simd)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${area}/CMakeLists.txt)
        add_subdirectory(unit/${area})
    endif()
endforeach()
add_subdirectory(app)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regression/CMakeLists.txt)
    add_subdirectory(regression)
endif()
