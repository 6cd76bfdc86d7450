cmake_minimum_required(VERSION 3.25)
project(tripla VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# x86-64-v3 (AVX2 + FMA) is the ISA floor: SIMD kernels need no runtime dispatch and
# std::fma is one instruction. The bench preset sets "native".
set(TRIPLA_ARCH "x86-64-v3" CACHE STRING "Value passed to -march")
option(TRIPLA_ASSERTS "Enable TRIPLA_ASSERT checks" OFF)
option(TRIPLA_SANITIZE "Build with ASan and UBSan" OFF)

add_library(tripla_warnings INTERFACE)
target_compile_options(tripla_warnings INTERFACE
    -Wall -Wextra -Wpedantic -Wshadow -Wdouble-promotion -Wfloat-conversion
    -Wimplicit-fallthrough
    # GCC 12 reports false -Wrestrict overlaps inside std::string concatenation at -O3
    # (GCC bug 105329), which would fail every warnings-as-errors build that joins strings.
    -Wno-restrict)

# -ffp-contract=off: GCC fuses a*b+c into FMA whenever -march allows it, so results would
# depend on the CPU flag (docs/numerics.md, fact 1). std::fma is written where an
# algorithm wants it. Never -ffast-math: the intersectors rely on NaN semantics.
add_library(tripla_fp INTERFACE)
target_compile_options(tripla_fp INTERFACE -ffp-contract=off -march=${TRIPLA_ARCH})
# Link a shared library only into the binaries that use it: tripla_core is static, and without
# --as-needed every test binary would load OpenImageIO's ~260 shared libraries at start-up
# (0.4 s a test, most of the quick suite's time).
target_link_options(tripla_fp INTERFACE -Wl,--as-needed)
if(TRIPLA_ASSERTS)
    target_compile_definitions(tripla_fp INTERFACE TRIPLA_ENABLE_ASSERTS=1)
endif()
if(TRIPLA_SANITIZE)
    target_compile_options(tripla_fp INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
    target_link_options(tripla_fp INTERFACE -fsanitize=address,undefined)
endif()
# libFuzzer builds (clang only, tests/fuzz/README.md): the code that reads untrusted input
# carries libFuzzer's coverage instrumentation (core/CMakeLists.txt); the fuzz targets
# themselves link -fsanitize=fuzzer.
option(TRIPLA_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
# TRIPLA_TEST_SCOPE: `all` builds every tool and test. `tests` (the ci and sanitize-ci presets,
# which CI runs) builds what the test suite runs at the build's own optimisation: tripla,
# tripla_image_diff, every test executable and the fuzz targets. The study and benchmark tools
# (tools/study_isect, tools/bench_rays, tools/gen_env) and the regression's
# reference writer and Blender comparison (tripla_regression_refs, tripla_blender_match) are
# run by no test, and compiling them at -O3 took 141 of the `ci` build's 481 s of job time
# (.ninja_log, 8e633f2; docs/performance.md, "Build and test time").
# TRIPLA_TOOLS_CHECK (the ci preset) still checks those tools in the `tests` scope: the
# benchmarks, the study and gen_env compiled with -fsyntax-only (parsed, their templates
# instantiated, warnings as errors, no code generated or linked: tools/CMakeLists.txt), a
# check that they compile against today's core at a fifth of the cost of -O0 (measure with the
# release or bench build); the two regression tools at the tests' optimisation
# (tests/regression/CMakeLists.txt).
set(TRIPLA_TEST_SCOPE all CACHE STRING "What to build and test: all, or tests (what the test suite runs)")
set_property(CACHE TRIPLA_TEST_SCOPE PROPERTY STRINGS all tests)
if(NOT TRIPLA_TEST_SCOPE MATCHES "^(all|tests)$")
    message(FATAL_ERROR "TRIPLA_TEST_SCOPE is '${TRIPLA_TEST_SCOPE}'; expected all or tests")
endif()
option(TRIPLA_TOOLS_CHECK "In the tests scope, check that the tools no test runs compile (-fsyntax-only)" OFF)
# TRIPLA_BUILD_TOOLS: whether the tools no test runs are configured at all;
# TRIPLA_TOOLS_SYNTAX_ONLY: whether they are only checked, not built.
set(TRIPLA_BUILD_TOOLS OFF)
set(TRIPLA_TOOLS_SYNTAX_ONLY OFF)
if(TRIPLA_TEST_SCOPE STREQUAL "all")
    set(TRIPLA_BUILD_TOOLS ON)
elseif(TRIPLA_TOOLS_CHECK)
    set(TRIPLA_BUILD_TOOLS ON)
    set(TRIPLA_TOOLS_SYNTAX_ONLY ON)
endif()

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(TBB CONFIG REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)
find_package(OpenImageIO CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
# The glTF loader's mesh decoders: EXT_meshopt_compression (libmeshoptimizer-dev) and
# KHR_draco_mesh_compression (libdraco-dev); both ship CMake package files.
find_package(meshoptimizer CONFIG REQUIRED)
find_package(draco CONFIG REQUIRED)
pkg_check_modules(GMPXX REQUIRED IMPORTED_TARGET gmpxx gmp)
pkg_check_modules(MPFR REQUIRED IMPORTED_TARGET mpfr)
find_package(embree 3 CONFIG QUIET)

add_subdirectory(core)
# The seeded geometry helpers and the named hard-case generators are shared by the tests and
# by tools/study_isect, so they are built even without tests.
add_subdirectory(tests/support)
add_subdirectory(tests/hard/cases)
add_subdirectory(app)
add_subdirectory(tools)

include(CTest)
if(BUILD_TESTING)
    find_package(GTest CONFIG REQUIRED)
    add_subdirectory(tests)
endif()
