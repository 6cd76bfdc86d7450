#pragma once
/// Float infinity, shared by the tests that need it (rays without a far limit, non-finite
/// inputs), so that test files of one executable can be compiled together (the unity build
/// of tests/CMakeLists.txt) without redefining or shadowing it.
#include <limits>

namespace tripla::test {

inline constexpr float inf = std::numeric_limits<float>::infinity();

}  // namespace tripla::test
