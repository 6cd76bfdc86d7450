# One test executable per area so that areas build and run independently; every TEST is its
# own ctest entry (gtest_discover_tests) with a label and a timeout.
include(GoogleTest)

# tripla_add_tests(<name> LABEL <quick|slow|regression> TIMEOUT <s> SOURCES <files...>)
function(tripla_add_tests name)
    cmake_parse_arguments(arg "" "LABEL;TIMEOUT" "SOURCES" ${ARGN})
    add_executable(${name} ${arg_SOURCES})
    # stdc++ right after GoogleTest: Debian's libgtest.a refers to std::string members that
    # GCC 12 in C++20 mode also emits, weak, into every object of tripla_core; unless the
    # shared libstdc++ resolves them first, the linker pulls arbitrary core objects (and with
    # them OpenImageIO's ~260 shared libraries, 0.3 s of start-up per test) into every test.
    target_link_libraries(${name} PRIVATE tripla_core tripla_test_support tripla_warnings
                                          GTest::gtest GTest::gtest_main stdc++)
    gtest_discover_tests(${name}
        PROPERTIES LABELS ${arg_LABEL} TIMEOUT ${arg_TIMEOUT}
        DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(hard)
foreach(area math geom bvh scene sampling shading render image)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${area}/CMakeLists.txt)
        add_subdirectory(unit/${area})
    endif()
endforeach()
add_subdirectory(app)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regression/CMakeLists.txt)
    add_subdirectory(regression)
endif()
add_subdirectory(fuzz)
