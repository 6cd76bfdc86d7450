// shared_edge and shared_vertex: rays aimed exactly at the shared edges and vertices of a
// closed mesh, each crossing its fan exactly once (tests/hard/cases/mesh_cases.cpp). A ray
// that no fan triangle accepts is a hole.
#include <gtest/gtest.h>

#include "case_eval.h"
#include "geom/records.h"

namespace tripla {
namespace {

struct MeshVariant {
    bool vertices;
    double scale, offset;
};
const MeshVariant variants[] = {{false, 1.0, 0.0}, {false, 1.0, 1e3}, {false, 1e-6, 0.0},
                                {true, 1.0, 0.0},  {true, 1.0, 1e3},  {true, 1e-6, 0.0}};

struct MeshFixture {
    hard::MeshCase c;
    std::vector<ExactResult> truth;
};

const MeshFixture& fixture(int i) {
    static std::vector<MeshFixture> all = [] {
        std::vector<MeshFixture> v;
        std::uint64_t seed = 100;
        for (const MeshVariant& m : variants) {
            MeshFixture f{hard::shared_mesh(m.vertices, m.scale, m.offset, 8000, seed++), {}};
            f.truth = hard::exact_truth(f.c);
            v.push_back(std::move(f));
        }
        return v;
    }();
    return all[static_cast<std::size_t>(i)];
}

TEST(SharedMesh, EveryRayCrossesItsFan) {
    for (int i = 0; i < 6; ++i) {
        const hard::MeshStats s = hard::evaluate<ExactTri>(fixture(i).c, fixture(i).truth);
        EXPECT_EQ(s.exact_empty, 0u) << fixture(i).c.name << " " << fixture(i).c.param;
        EXPECT_EQ(s.holes, 0u);
    }
}

TEST(WatertightTri, SharedEdgeAndVertexHaveNoHoles) {
    for (int i = 0; i < 6; ++i) {
        const hard::MeshStats s = hard::evaluate<WatertightTri>(fixture(i).c, fixture(i).truth);
        EXPECT_EQ(s.holes, 0u) << fixture(i).c.name << " " << fixture(i).c.param;
    }
}

// The weakness the hole-free records avoid: precomputed records decide each triangle
// independently, so rays through a shared edge leak. Asserting that holes occur also proves
// that the rays really land within rounding distance of the edges (the regime is reached).
template <class R>
void expect_holes() {
    const std::string_view name = R::name();
    for (int i = 0; i < 6; ++i) {
        const hard::MeshStats s = hard::evaluate<R>(fixture(i).c, fixture(i).truth);
        EXPECT_GT(s.holes, s.rays / 100) << name << " " << fixture(i).c.name << " " << fixture(i).c.param;
    }
}
TEST(PlanesTri, SharedEdgeLeaksAsDocumented) { expect_holes<PlanesTri>(); }
TEST(ProjectionTri, SharedEdgeLeaksAsDocumented) { expect_holes<ProjectionTri>(); }
TEST(MollerTri, SharedEdgeLeaksAsDocumented) { expect_holes<MollerTri>(); }

}  // namespace
}  // namespace tripla
