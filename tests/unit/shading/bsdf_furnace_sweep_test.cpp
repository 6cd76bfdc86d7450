// Slow white-furnace sweep: 11 x 11 (metallic, roughness) x 8 angles with 200000
// samples each, against the bounds that hold for the specified model: <= 1 for metals at
// every angle and for every material at cos(theta_o) >= 0.75 (measured with 2e5 samples:
// the grid's largest albedo at cos 0.75 is 1.0000, the smooth metal; the first excess
// appears near cos 0.7, 1.0011 for metallic 0, roughness 0.3, and grows towards grazing,
// see GltfBsdf.DielectricFresnelMixGainsEnergyAtGrazing), and exactly 1 for the
// Lambertian case.
#include <gtest/gtest.h>

#include "unit/shading/bsdf_test_util.h"

namespace tripla {
namespace {

TEST(GltfBsdfSlow, WhiteFurnaceSweep) {
    unsigned seed = 1000;
    for (int im = 0; im <= 10; ++im) {
        for (int ir = 0; ir <= 10; ++ir) {
            const float m = 0.1f * static_cast<float>(im), r = 0.1f * static_cast<float>(ir);
            for (float c : {1.0f, 0.9f, 0.8f, 0.75f, 0.5f, 0.25f, 0.1f, 0.02f}) {
                const GltfBsdf b(test::white(m, r));
                const test::Estimate e =
                    test::albedo_by_sampling(b, test::direction_at(c), 200000, seed++);
                const double bound = 1.0 + test::kSigmas * e.std_error + test::kRoundingSlack;
                if (im == 10 || c >= 0.75f) {
                    EXPECT_LE(e.mean, bound) << "metallic " << m << " roughness " << r
                                             << " cos " << c;
                }
                const GltfBsdf lambert(test::white(0.0f, r, 0.0f));
                EXPECT_EQ(test::albedo_by_sampling(lambert, test::direction_at(c), 1000, 1).mean,
                          1.0);
            }
        }
    }
}

}  // namespace
}  // namespace tripla
