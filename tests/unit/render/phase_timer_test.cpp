// The render's phase profile (render/phase_timer.h): it counts the phase a thread is tagged
// with, only one profile runs at a time, and profiling a render leaves its image unchanged.
#include "render/phase_timer.h"

#include <gtest/gtest.h>

#include <bit>
#include <chrono>
#include <string>

#include "render/render.h"
#include "scene/gltf_load.h"

namespace tripla {
namespace {

// Spins in `phase` until the profile has counted `signals` or `limit` has passed.
void spin_in(Phase phase, const PhaseProfile& profile, std::uint64_t signals, std::chrono::seconds limit) {
    const auto end = std::chrono::steady_clock::now() + limit;
    volatile std::uint64_t sink = 0;
    PhaseTimer::in(phase, [&] {
        while (profile.shares().signals < signals && std::chrono::steady_clock::now() < end)
            for (int i = 0; i < 100000; ++i) sink = sink + static_cast<std::uint64_t>(i);
    });
}

TEST(PhaseProfile, CountsTheTaggedPhase) {
    PhaseProfile profile;
    ASSERT_TRUE(profile.active());
    spin_in(Phase::trace, profile, 20, std::chrono::seconds(20));
    const PhaseShares s = profile.shares();
    ASSERT_GE(s.signals, 20u) << "no profiling signals in 20 s of spinning";
    // Idle TBB workers of earlier tests may still spin for a moment: "other", not trace.
    EXPECT_GE(s.trace, 0.8);
    EXPECT_EQ(s.shade + s.sample + s.film, 0.0);
    EXPECT_DOUBLE_EQ(s.trace + s.shade + s.sample + s.film + s.other, 1.0);
}

TEST(PhaseProfile, OneAtATime) {
    PhaseProfile first;
    ASSERT_TRUE(first.active());
    {
        PhaseProfile second;
        EXPECT_FALSE(second.active());
        EXPECT_EQ(second.shares().signals, 0u);
    }
    EXPECT_TRUE(first.active());
}

TEST(PhaseProfile, SameImageWithPhases) {
    for (const char* name : {"cornell-box.gltf", "materials.gltf"}) {
        const Scene scene = load_gltf(std::string(TRIPLA_SOURCE_DIR "/scenes/") + name);
        RenderOptions o;
        o.width = 64;
        o.height = 48;
        o.spp = 16;
        o.threads = 2;
        const RenderResult plain = render(scene, o);
        o.phase_times = true;
        const RenderResult profiled = render(scene, o);
        EXPECT_EQ(plain.stats.phases.signals, 0u);
        ASSERT_EQ(plain.rgb.size(), profiled.rgb.size());
        for (std::size_t i = 0; i < plain.rgb.size(); ++i)
            ASSERT_EQ(std::bit_cast<std::uint32_t>(plain.rgb[i]), std::bit_cast<std::uint32_t>(profiled.rgb[i]))
                << name << " value " << i;
        const PhaseShares& p = profiled.stats.phases;
        if (p.signals > 0) {
            EXPECT_NEAR(p.trace + p.shade + p.sample + p.film + p.other, 1.0, 1e-12);
            EXPECT_GT(p.trace + p.shade, 0.0);
        }
    }
}

}  // namespace
}  // namespace tripla
