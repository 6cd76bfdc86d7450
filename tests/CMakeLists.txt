# One test executable per area so that areas build and run independently; every TEST is its
# own ctest entry (gtest_discover_tests) with a label and a timeout.
include(GoogleTest)

# The test sources compile at -O1 in Release builds (the `ci` preset) and in RelWithDebInfo
# (the sanitized build), not at the build's -O3 / -O2: the builds were 60 % of CI's time and
# the test objects about half of each (tools/time_commands.sh at 810dc0f, 2-core guest: the
# `ci` build 690 s of CPU, the sanitized one 759 s, the `ci` tests 333 s; .ninja_log shares).
# GCC 12, one compile of the tests_scene unity TU: 46.5 s
# of CPU at -O2, 28.0 s at -O1 (at -O3, unit/bvh/wide_bvh_simd_test.cpp alone took 58 s
# against 33 s at -O2). What they test keeps the shipped level, because tripla_core, the app
# and the tools are compiled outside this directory at -O3 (which the traversal needs: the
# release bench's primary rays on the dragon ran 0.85 of Embree at -O2 against 1.06 at -O3;
# tests/fuzz/README.md, "CI"): the regression renders cost the same CPU from an -O1 test
# object (ImageRegression.MatchesItsReference/*_planes: 1.84-1.89 s against 1.82-1.96 s at
# -O2), while the tests that instantiate a traversal themselves run 0-20 % slower
# (tripla_tests_bvh 21.5-22.4 s against 17.5-21.2 s, loaded 2-core guest). Header templates
# a test instantiates itself (a traversal over a record) are compiled at -O1 in that test,
# and the linker may keep that copy for the core's calls in the test binary too; with
# -ffp-contract=off and no fast-math every level gives the same IEEE results, except where
# GCC 12's -O3 SLP miscompile strikes (docs/numerics.md, fact 2), which -O1 avoids. The test
# that guards against that miscompile compiles at -O3, where it can fail
# (unit/math/CMakeLists.txt).
add_compile_options($<$<CONFIG:Release,RelWithDebInfo>:-O1>)
# Unity build: each test executable compiles as one translation unit (the float_bits test,
# at its own -O3, alone), so GoogleTest, the core's headers and the templates the files share
# are parsed and instantiated once per executable rather than once per file. Rebuilding the
# `ci` build's test objects took 748 s of CPU before and 535 s after (GCC 12, -j2, AMD EPYC,
# 2 cores; `find build/ci/tests -name '*.o' -delete && time cmake --build build/ci -j2`).
# A test file therefore keeps its file-local names distinct from its neighbours' and shares
# common helpers through a header (support/infinity.h, unit/bvh/bvh_checks.h).
# TRIPLA_TESTS_UNITY=OFF (the dev preset, the edit loop) compiles each test file alone: an
# edit then recompiles one file, not its executable's whole unity unit, and a file that
# lacks an include it needs fails there instead of compiling on its neighbour's.
option(TRIPLA_TESTS_UNITY "Compile each test executable as one unity translation unit" ON)
set(CMAKE_UNITY_BUILD ${TRIPLA_TESTS_UNITY})
set(CMAKE_UNITY_BUILD_BATCH_SIZE 0)

# TRIPLA_TESTS_PER_EXECUTABLE (the sanitize presets): one ctest entry per test executable,
# which runs all its TESTs in one process, instead of one entry per TEST. Under ASan each
# process starts slowly and builds its shared fixtures (exact references, meshes, BVHs) again;
# one process per TEST would pay that once per TEST (tests/fuzz/README.md, "CI"). Its timeout:
# 1500 s, far above the 16 s of sanitize-ci's longest (tripla_tests_scene), so that a slow
# machine cannot make it fail; a hang still fails.
option(TRIPLA_TESTS_PER_EXECUTABLE "One ctest entry per test executable (sanitize preset)" OFF)
# The same suites compile some typed tests for fewer types there (TRIPLA_TESTS_SANITIZED_SUBSET:
# support/record_types.h says which and why).
if(TRIPLA_TESTS_PER_EXECUTABLE)
    add_compile_definitions(TRIPLA_TESTS_SANITIZED_SUBSET=1)
endif()

# tripla_add_tests(<name> LABEL <quick|slow|regression> TIMEOUT <s>
#                  [SANITIZED_SUBSET <gtest filter> | NOT_SANITIZED] [SANITIZED_COST <s>]
#                  SOURCES <files...>)
# The statistical suites repeat one render path at many samples, seeds and offsets; a
# sanitizer finds a memory or UB error on a path, not on its thousandth sample, and these
# suites were most of the sanitized suite's time (CI, tests/fuzz/README.md). So under
# TRIPLA_TESTS_PER_EXECUTABLE a suite may run only SANITIZED_SUBSET, the TESTs that take each
# of its paths once, or (NOT_SANITIZED) not at all when its code is the quick suites' code;
# the GCC `ci` workflow always runs every TEST.
# SANITIZED_COST: the executable's seconds in the sanitized suite, its ctest COST. Without
# timings of its own (a clean clone, as in CI) ctest -j2 starts the tests of the highest COST
# first and the rest in the order they are declared, which put the three longest executables
# (the regression suites) last, to end on one core: on the sanitized suite's times of
# b60068c (loaded 2-core guest) its two slots end at 239 s, and at 222 s when the five longest
# executables carry their COST (longest first; the fuzz targets' COST is higher still).
function(tripla_add_tests name)
    cmake_parse_arguments(arg "NOT_SANITIZED" "LABEL;TIMEOUT;SANITIZED_SUBSET;SANITIZED_COST" "SOURCES" ${ARGN})
    if(TRIPLA_TESTS_PER_EXECUTABLE AND arg_NOT_SANITIZED)
        return()
    endif()
    add_executable(${name} ${arg_SOURCES})
    # stdc++ right after GoogleTest: Debian's libgtest.a refers to std::string members that
    # GCC 12 in C++20 mode also emits, weak, into every object of tripla_core; unless the
    # shared libstdc++ resolves them first, the linker pulls arbitrary core objects (and with
    # them OpenImageIO's ~260 shared libraries, 0.3 s of start-up per test) into every test.
    target_link_libraries(${name} PRIVATE tripla_core tripla_test_support tripla_warnings
                                          GTest::gtest GTest::gtest_main stdc++)
    if(TRIPLA_TESTS_PER_EXECUTABLE)
        set(subset "")
        if(arg_SANITIZED_SUBSET)
            set(subset --gtest_filter=${arg_SANITIZED_SUBSET})
        endif()
        add_test(NAME ${name} COMMAND ${name} ${subset})
        # A subset that selects nothing (a renamed TEST) would exit 0: fail it instead.
        set_tests_properties(${name} PROPERTIES LABELS ${arg_LABEL} TIMEOUT 1500
                                                FAIL_REGULAR_EXPRESSION "\\[==========\\] 0 tests from")
        if(arg_SANITIZED_COST)
            set_tests_properties(${name} PROPERTIES COST ${arg_SANITIZED_COST})
        endif()
        return()
    endif()
    gtest_discover_tests(${name}
        PROPERTIES LABELS ${arg_LABEL} TIMEOUT ${arg_TIMEOUT}
        DISCOVERY_TIMEOUT 60)
endfunction()

set(_unit_areas math geom bvh scene sampling shading render image)
add_subdirectory(hard)
foreach(area IN LISTS _unit_areas)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${area}/CMakeLists.txt)
        add_subdirectory(unit/${area})
    endif()
endforeach()
add_subdirectory(app)
add_subdirectory(hostile)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regression/CMakeLists.txt)
    add_subdirectory(regression)
endif()
add_subdirectory(fuzz)
