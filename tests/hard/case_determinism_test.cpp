// The hard-case generators give the same floats with every compiler. C++ leaves the order in
// which the arguments of one call (or the operands of one +) are evaluated unspecified: GCC
// evaluates emit(..., rng.uniform_in_cube(1), rng.unit_vector(), rng.uniform(2, 8), ...)
// right to left, clang 14 left to right, so the two builds would test different rays (clang's
// grazing angle=1e-02 set would hold a ray that planes-local-robust accepts 0.014 outside an
// edge, within its widening). Each draw is its own statement, in GCC's order, so that the
// cases (and every number measured on them) are GCC's with both compilers.
//
// The constants are FNV-1a hashes of the generated bits, the same from GCC 12 (-O3, ci
// preset) and clang 14 (-O2, sanitize preset). A deliberate change of a generator changes
// them: print the new values with --gtest_filter=HardCases.* and update them here.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "hard_cases.h"

namespace tripla {
namespace {

class Fnv1a {
public:
    void add(float x) {
        const auto bits = std::bit_cast<std::uint32_t>(x);
        for (int byte = 0; byte < 4; ++byte) {
            hash_ ^= (bits >> (8 * byte)) & 0xffu;
            hash_ *= 1099511628211ull;  // the 64-bit FNV prime
        }
    }
    void add(Vec3f v) { add(v.x), add(v.y), add(v.z); }
    std::uint64_t value() const { return hash_; }

private:
    std::uint64_t hash_ = 14695981039346656037ull;  // the 64-bit FNV offset basis
};

std::uint64_t hash_case(const std::vector<Triangle>& tris, const std::vector<Ray>& rays) {
    Fnv1a h;
    for (const Triangle& t : tris) h.add(t.v0), h.add(t.v1), h.add(t.v2);
    for (const Ray& r : rays) h.add(r.o), h.add(r.t_min), h.add(r.d), h.add(r.t_max);
    return h.value();
}

void expect_hash(const std::string& what, std::uint64_t got, std::uint64_t want) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "0x%016llxull", static_cast<unsigned long long>(got));
    EXPECT_EQ(got, want) << what << ": generated " << buf;
}

TEST(HardCases, PairCasesAreTheSameOnEveryCompiler) {
    // The cases, seeds and sizes of tests/hard/pair_cases_test.cpp, then two random sets.
    const int n = 2000;
    std::vector<hard::PairCase> list = hard::named_pair_cases(n, 200);
    std::uint64_t seed = 200 + list.size();
    list.push_back(hard::random_pairs(n, seed++));
    list.push_back(hard::random_blocks(100, 20, seed++));
    const std::uint64_t want[] = {
        0x9018193b3fb9f8d2ull, 0x1ef77be4df529ac6ull, 0x3a5441138fd0a31aull,
        0x8bcc2623bd2deeeaull, 0x730e44b62a88d965ull, 0x3d03231de8973a00ull,
        0x9eab141c65fc7db2ull, 0x542c117db4a8bd5full, 0xb6bb6426679e6e34ull,
        0xa513ffb46bf3bab0ull, 0x0a70c411c189d0eaull, 0xd7ef18815f09fddeull,
        0xaaafe9be0656f966ull, 0x1aa792b5014b1e86ull, 0x67d6f0f0e9f15a51ull,
        0x43445785738d4decull, 0xa6cc607889fd6b12ull, 0x00a92be8cbf585ddull,
    };
    ASSERT_EQ(list.size(), std::size(want));
    for (std::size_t i = 0; i < list.size(); ++i)
        expect_hash(list[i].name + " " + list[i].param, hash_case(list[i].tris, list[i].rays), want[i]);
}

TEST(HardCases, MeshCasesAreTheSameOnEveryCompiler) {
    const hard::MeshCase edges = hard::shared_mesh(false, 1.0, 1e3, 1500, 73);
    const hard::MeshCase vertices = hard::shared_mesh(true, 1e-3, 0.0, 1500, 74);
    expect_hash("shared_mesh edges", hash_case(edges.tris, edges.rays), 0xaa3fd2944a036974ull);
    expect_hash("shared_mesh vertices", hash_case(vertices.tris, vertices.rays), 0x7c30ecc47cff6996ull);
}

}  // namespace
}  // namespace tripla
