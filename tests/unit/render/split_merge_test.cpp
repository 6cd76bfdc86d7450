// Split renders put back together (split/merge_parts.h): crops merge to the whole render
// bit for bit, sample ranges to float rounding (the bound is derived below), through files
// too; parts that do not belong together are refused with the files named.
#include "split/merge_parts.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "split/merged_report.h"
#include "render/render.h"
#include "scene/scene_hash.h"
#include "scene/gltf_load.h"

namespace tripla {
namespace {

std::string scene_path(const char* name) { return std::string(TRIPLA_SOURCE_DIR "/scenes/") + name; }

const Scene& scene(const char* name) {
    static std::map<std::string, Scene> cache;
    auto it = cache.find(name);
    if (it == cache.end()) it = cache.emplace(name, load_gltf(scene_path(name))).first;
    return it->second;
}

// 45 x 34: neither side a multiple of the 16-pixel tile, so crops cut through tiles.
RenderOptions whole(std::uint32_t spp) {
    RenderOptions o;
    o.width = 45;
    o.height = 34;
    o.spp = spp;
    o.threads = 2;
    o.seed = 11;
    o.aovs = {true, true, true};
    return o;
}

RenderPart part_of(const char* name, const RenderOptions& o, const std::string& label) {
    RenderProvenance prov;
    prov.scene = scene_path(name);
    prov.scene_hash = scene_hash(prov.scene);
    prov.seed = o.seed;
    prov.max_depth = o.max_depth;
    prov.environment = o.environment;
    RenderPart p = render_part(render(scene(name), o), prov);
    p.name = label;
    return p;
}

RenderPart crop(const char* name, RenderOptions o, PixelRegion r, const std::string& label) {
    o.crop = r;
    return part_of(name, o, label);
}

RenderPart samples(const char* name, RenderOptions o, std::uint32_t first, std::uint32_t count,
                   const std::string& label) {
    o.sample_first = first;
    o.sample_count = count;
    return part_of(name, o, label);
}

float value(const RenderPart& p, int x, int y, const std::string& channel) {
    const int c = p.image.channel_index(channel);
    EXPECT_GE(c, 0) << channel;
    return p.image.at(x - p.window.x, y - p.window.y, c);
}

/// Expects the two images to have the same channels (in any order: OpenEXR files keep
/// them sorted) and the same bits in each value.
void expect_same_bits(const RenderPart& a, const RenderPart& b, const char* what) {
    ASSERT_EQ(a.image.channels.size(), b.image.channels.size()) << what;
    ASSERT_EQ(a.image.width, b.image.width) << what;
    ASSERT_EQ(a.image.height, b.image.height) << what;
    for (const std::string& c : a.image.channels) {
        const int ca = a.image.channel_index(c), cb = b.image.channel_index(c);
        ASSERT_GE(cb, 0) << what << ": no channel " << c;
        for (int y = 0; y < a.image.height; ++y)
            for (int x = 0; x < a.image.width; ++x)
                ASSERT_EQ(std::bit_cast<std::uint32_t>(a.image.at(x, y, ca)), std::bit_cast<std::uint32_t>(b.image.at(x, y, cb)))
                    << what << ": pixel " << x << "," << y << " " << c << ": " << a.image.at(x, y, ca) << " vs "
                    << b.image.at(x, y, cb);
    }
}

TEST(MergeParts, CropsGiveTheWholeRenderBitForBit) {
    for (const char* name : {"cornell-box.gltf", "materials.gltf"}) {
        const RenderOptions o = whole(4);
        const RenderPart full = part_of(name, o, "whole.exr");
        // Four uneven crops; the cuts at x = 17 and y = 11 fall inside tiles.
        const std::vector<RenderPart> parts = {crop(name, o, {0, 0, 17, 11}, "a.exr"),
                                               crop(name, o, {17, 0, 45, 11}, "b.exr"),
                                               crop(name, o, {0, 11, 17, 34}, "c.exr"),
                                               crop(name, o, {17, 11, 45, 34}, "d.exr")};
        const MergedRender m = merge_parts(parts);
        expect_same_bits(m.whole, full, name);
        EXPECT_EQ(m.info.parts, 4u);
        EXPECT_EQ(m.info.sample_count, 4u);
    }
}

/// The bound for one value merged from sample ranges, against the whole render.
/// The whole render's value is fl(S / N) with S the sum of its N samples (in double: its
/// rounding, ~N * 2^-53 relative, is far below float's and covered by the slack). Part k
/// holds m_k = fl(S_k / n_k) = (S_k / n_k)(1 + d_k), |d_k| <= u = 2^-24, so the merge's
/// sum_k (n_k / N) m_k differs from S / N by at most u * sum_k (n_k / N) |m_k| (times
/// 1 + u). Both results are then rounded to float, each by at most half an ulp of itself.
/// For Z the weights are the hit counts h_k / H instead of n_k / N.
double merge_bound(const std::vector<double>& weights, const std::vector<double>& part_values, float merged,
                   float single) {
    double weighted = 0;
    for (std::size_t k = 0; k < weights.size(); ++k) weighted += weights[k] * std::abs(part_values[k]);
    const auto half_ulp = [](float v) {
        const float a = std::abs(v);
        return 0.5 * static_cast<double>(std::nextafter(a, INFINITY) - a);
    };
    const double u = std::ldexp(1.0, -24);
    return u * (1 + u) * weighted * (1 + 1e-9) + half_ulp(merged) + half_ulp(single);
}

TEST(MergeParts, SampleRangesGiveTheWholeRenderToFloatRounding) {
    const std::uint32_t spp = 16;
    const RenderOptions o = whole(spp);
    const char* name = "cornell-box.gltf";
    const RenderPart full = part_of(name, o, "whole.exr");
    // Unequal ranges, so a merge that forgot the weights would be far off (checked below).
    const std::vector<RenderPart> parts = {samples(name, o, 0, 3, "s0.exr"), samples(name, o, 3, 5, "s3.exr"),
                                           samples(name, o, 8, 8, "s8.exr")};
    const MergedRender m = merge_parts(parts);
    ASSERT_EQ(m.whole.image.channels, full.image.channels);
    EXPECT_LT(m.whole.image.channel_index(depth_hits_channel), 0) << "a complete merge needs no hit counts";

    int inexact = 0, unweighted_outside = 0, checked = 0, rgb_checked = 0, depth_checked = 0;
    for (int y = 0; y < 34; ++y)
        for (int x = 0; x < 45; ++x)
            for (const std::string& c : full.image.channels) {
                const float single = value(full, x, y, c);
                const float merged = value(m.whole, x, y, c);
                std::vector<double> w, v;
                double unweighted = 0;
                if (c == "Z") {
                    double hits = 0;
                    for (const RenderPart& p : parts) hits += static_cast<double>(value(p, x, y, depth_hits_channel));
                    if (hits == 0) {  // every sample missed
                        EXPECT_EQ(merged, INFINITY) << x << "," << y;
                        EXPECT_EQ(single, INFINITY) << x << "," << y;
                        continue;
                    }
                    for (const RenderPart& p : parts) {
                        const double h = static_cast<double>(value(p, x, y, depth_hits_channel));
                        if (h > 0) w.push_back(h / hits), v.push_back(static_cast<double>(value(p, x, y, c)));
                    }
                    ++depth_checked;
                } else {
                    for (const RenderPart& p : parts) {
                        w.push_back(static_cast<double>(part_info(p).sample_count) / spp);
                        v.push_back(static_cast<double>(value(p, x, y, c)));
                        unweighted += v.back() / static_cast<double>(parts.size());
                    }
                }
                const double err = std::abs(static_cast<double>(merged) - static_cast<double>(single));
                const double bound = merge_bound(w, v, merged, single);
                ASSERT_LE(err, bound) << "pixel " << x << "," << y << " " << c << ": merged " << std::hexfloat << merged
                                      << " single " << single;
                ++checked;
                inexact += merged != single;
                if (c == "R" || c == "G" || c == "B") {
                    ++rgb_checked;
                    unweighted_outside += std::abs(unweighted - static_cast<double>(single)) > bound;
                }
            }
    EXPECT_GT(checked, 45 * 34 * 9);
    EXPECT_GT(depth_checked, 45 * 34 / 2);
    // The bound is not vacuous: an unweighted mean of the parts breaks it for most radiance
    // values (albedo and normals are often the same in every sample, so any mean gets them).
    EXPECT_GT(unweighted_outside, rgb_checked / 2);
    std::printf("%d of %d values differ from the single render by rounding\n", inexact, checked);
}

TEST(MergeParts, CropsOfSampleRangesMerge) {
    const RenderOptions o = whole(6);
    const char* name = "cornell-box.gltf";
    const RenderPart full = part_of(name, o, "whole.exr");
    RenderOptions left = o, right = o;
    left.crop = PixelRegion{0, 0, 20, 34};
    right.crop = PixelRegion{20, 0, 45, 34};
    // Left in two sample ranges, right whole: its pixels are copied and so exact.
    const std::vector<RenderPart> parts = {samples(name, left, 0, 2, "l0.exr"), samples(name, left, 2, 4, "l2.exr"),
                                           part_of(name, right, "r.exr")};
    const MergedRender m = merge_parts(parts);
    for (int y = 0; y < 34; ++y)
        for (int x = 20; x < 45; ++x)
            for (const std::string& c : full.image.channels)
                ASSERT_EQ(std::bit_cast<std::uint32_t>(value(m.whole, x, y, c)),
                          std::bit_cast<std::uint32_t>(value(full, x, y, c)));
    for (int y = 0; y < 34; ++y)
        for (int x = 0; x < 20; ++x)
            EXPECT_NEAR(value(m.whole, x, y, "R"), value(full, x, y, "R"), 1e-6f * (1 + value(full, x, y, "R")));
}

/// A directory that removes itself.
struct TempDir {
    std::filesystem::path path;
    TempDir() {
        path = std::filesystem::temp_directory_path() / ("tripla-merge-test-" + std::to_string(getpid()));
        std::filesystem::create_directories(path);
    }
    ~TempDir() { std::filesystem::remove_all(path); }
};

TEST(MergeParts, CropsRoundTripThroughFilesWithTheirDataWindow) {
    TempDir dir;
    const RenderOptions o = whole(2);
    const char* name = "cornell-box.gltf";
    const RenderPart full = part_of(name, o, "whole.exr");
    std::vector<RenderPart> read;
    const PixelRegion regions[] = {{0, 0, 45, 20}, {0, 20, 30, 34}, {30, 20, 45, 34}};
    for (std::size_t k = 0; k < 3; ++k) {
        const std::filesystem::path file = dir.path / ("part" + std::to_string(k) + ".exr");
        write_render_part(file, crop(name, o, regions[k], file.string()), false);
        read.push_back(read_render_part(file));
        EXPECT_EQ(read.back().window, (ExrWindow{static_cast<int>(regions[k].x0), static_cast<int>(regions[k].y0), 45, 34}));
        EXPECT_EQ(part_info(read.back()).region, regions[k]);
    }
    expect_same_bits(merge_parts(read).whole, full, "from files");
    // The atomic no-clobber write: a part that exists is not replaced.
    EXPECT_THROW(write_render_part(dir.path / "part0.exr", read[1], false), ImageIoError);
}

/// Expects merge_parts to refuse with a message containing every one of `texts`.
void expect_refused(const std::vector<RenderPart>& parts, const std::vector<std::string>& texts) {
    try {
        merge_parts(parts);
        ADD_FAILURE() << "merged parts that do not belong together; expected: " << texts.front();
    } catch (const PartError& e) {
        for (const std::string& t : texts) EXPECT_NE(std::string(e.what()).find(t), std::string::npos) << e.what();
    }
}

TEST(MergeParts, RefusesPartsThatDoNotBelongTogether) {
    const char* name = "cornell-box.gltf";
    RenderOptions o = whole(4);
    o.aovs = {};
    const RenderPart top = crop(name, o, {0, 0, 45, 17}, "top.exr");
    const RenderPart bottom = crop(name, o, {0, 17, 45, 34}, "bottom.exr");
    ASSERT_NO_THROW(merge_parts(std::vector<RenderPart>{top, bottom}));

    RenderOptions other = o;
    other.seed = 12;
    expect_refused({top, crop(name, other, {0, 17, 45, 34}, "seed12.exr")}, {"seed12.exr", "top.exr", "seed"});
    other = o;
    other.isect = isect_kinds().back();  // a record other than the default
    expect_refused({top, crop(name, other, {0, 17, 45, 34}, "proj.exr")}, {"proj.exr", "intersector"});
    other = o;
    other.height = 35;
    expect_refused({top, crop(name, other, {0, 17, 45, 35}, "tall.exr")}, {"tall.exr", "resolution"});
    other = o;
    other.max_depth = 3;
    expect_refused({top, crop(name, other, {0, 17, 45, 34}, "shallow.exr")}, {"shallow.exr", "max depth"});
    other = o;
    other.aovs.albedo = true;
    expect_refused({top, crop(name, other, {0, 17, 45, 34}, "aov.exr")}, {"aov.exr", "channels"});
    RenderPart other_scene = crop("materials.gltf", o, {0, 17, 45, 34}, "materials.exr");
    expect_refused({top, other_scene}, {"materials.exr", "scene hash"});

    expect_refused({top, bottom, crop(name, o, {10, 10, 20, 20}, "middle.exr")}, {"overlap", "top.exr", "middle.exr"});
    expect_refused({top, bottom, top}, {"top.exr", "twice"});
    expect_refused({top}, {"missing coverage", "pixel (0, 17)", "[0, 4)"});
    expect_refused({top, samples(name, o, 0, 3, "all3.exr")}, {"overlap", "all3.exr"});

    RenderOptions lower = o;
    lower.crop = PixelRegion{0, 17, 45, 34};
    expect_refused({top, samples(name, lower, 0, 1, "s0.exr"), samples(name, lower, 2, 2, "s2.exr")},
                   {"missing coverage", "[1, 2)"});

    RenderPart edited = bottom;
    edited.window.y = 16;  // the data window no longer matches tripla:region
    expect_refused({top, edited}, {"bottom.exr", "data window"});
    RenderPart stripped = bottom;
    stripped.metadata.clear();
    expect_refused({top, stripped}, {"bottom.exr", "not a tripla render part"});
    expect_refused({}, {"no parts"});
}

/// The options the provenance records as strings (--instancing, --bvh-quality), set on a
/// copy of a part: render_part writes what RenderProvenance says, part_info reads it back.
namespace {
RenderPart with_attribute(RenderPart part, const std::string& key, const std::string& value,
                          const std::string& label) {
    for (ImageAttribute& a : part.metadata)
        if (a.name == key) a.value = value;
    part.name = label;
    return part;
}
}  // namespace

TEST(MergeParts, RefusesOtherInstancingBvhQualityOrLightPickAndNonFiniteRadiance) {
    const char* name = "cornell-box.gltf";
    RenderOptions o = whole(2);
    o.aovs = {};
    const RenderPart top = crop(name, o, {0, 0, 45, 17}, "top.exr");
    const RenderPart bottom = crop(name, o, {0, 17, 45, 34}, "bottom.exr");
    EXPECT_EQ(part_info(top).instancing, "auto");
    EXPECT_EQ(part_info(top).bvh_quality, "fast");
    EXPECT_EQ(part_info(top).light_pick, "auto");
    expect_refused({top, with_attribute(bottom, "tripla:instancing", "off", "off.exr")},
                   {"off.exr", "instancing off differs from top.exr's auto"});
    expect_refused({top, with_attribute(bottom, "tripla:bvh_quality", "high", "high.exr")},
                   {"high.exr", "bvh quality high differs from top.exr's fast"});
    expect_refused({top, with_attribute(bottom, "tripla:light_pick", "bvh", "bvh.exr")},
                   {"bvh.exr", "light pick bvh differs from top.exr's auto"});
    RenderPart inf = bottom;
    inf.name = "inf.exr";
    inf.image.at(3, 2, inf.image.channel_index("G")) = INFINITY;
    inf.image.at(4, 2, inf.image.channel_index("B")) = NAN;
    expect_refused({top, inf}, {"inf.exr", "2 pixels hold an R, G or B value that is not finite"});
    ASSERT_NO_THROW(merge_parts(std::vector<RenderPart>{top, bottom}));
}

TEST(MergeParts, ReportSumsTheWorkAndTakesTheSlowestPart) {
    const char* name = "cornell-box.gltf";
    const RenderOptions o = whole(2);
    std::vector<RenderPart> parts = {crop(name, o, {0, 0, 45, 17}, "top.exr"), crop(name, o, {0, 17, 45, 34}, "bottom.exr")};
    const MergedRender m = merge_parts(parts);
    const nlohmann::json j = nlohmann::json::parse(merged_report_json(m, 1.5));
    const PartInfo a = part_info(parts[0]), b = part_info(parts[1]);
    const auto total = [](const PartInfo& p) { return p.load_ms + p.build_ms + p.render_ms; };
    // The parts' times went through float attributes: compare at float precision.
    EXPECT_NEAR(j["work_ms"]["render"].get<double>(), a.render_ms + b.render_ms, 1e-6 * (a.render_ms + b.render_ms));
    EXPECT_NEAR(j["work_ms"]["total"].get<double>(), total(a) + total(b), 1e-6 * (total(a) + total(b)));
    EXPECT_DOUBLE_EQ(j["wall_ms_slowest_part"].get<double>(), std::max(total(a), total(b)));
    EXPECT_EQ(j["slowest_part"].get<std::string>(), total(a) >= total(b) ? "top.exr" : "bottom.exr");
    EXPECT_EQ(j["rays"]["camera"].get<std::uint64_t>(), 45u * 34u * 2u);  // one per pixel and sample
    EXPECT_EQ(j["parts"].size(), 2u);
    EXPECT_EQ(j["spp"].get<std::uint32_t>(), 2u);
}

TEST(RenderSplit, RefusesCropsAndRangesOutsideTheImage) {
    RenderOptions o = whole(4);
    o.crop = PixelRegion{0, 0, 46, 10};
    EXPECT_NE(split_error(o, {45, 34}).find("outside the 45 x 34 image"), std::string::npos);
    o.crop = PixelRegion{5, 0, 5, 10};
    EXPECT_NE(split_error(o, {45, 34}).find("empty"), std::string::npos);
    o.crop.reset();
    o.sample_first = 3;
    o.sample_count = 2;
    EXPECT_NE(split_error(o, {45, 34}).find("--sample-range 3,2"), std::string::npos);
    o.sample_count = 1;
    EXPECT_EQ(split_error(o, {45, 34}), "");
    o.sample_first = 0xffffffffu;  // first + count wraps in 32 bits
    EXPECT_NE(split_error(o, {45, 34}), "");
    EXPECT_THROW(render(scene("cornell-box.gltf"), o), std::invalid_argument);
}

TEST(SceneHash, Fnv1aKnownValuesAndExternalBuffers) {
    // FNV-1a 64 test vectors (Fowler, Noll, Vo): "" is the offset basis, "a" 0xaf63dc4c8601ec8c.
    EXPECT_EQ(fnv1a64({}), 0xcbf29ce484222325ull);
    const unsigned char a[] = {'a'};
    EXPECT_EQ(fnv1a64(a), 0xaf63dc4c8601ec8cull);

    TempDir dir;
    const std::filesystem::path gltf = dir.path / "s.gltf";
    // One triangle whose three positions (36 bytes of floats) live in an external buffer.
    std::ofstream(gltf) << R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
                           R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],)"
                           R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"}],)"
                           R"("bufferViews":[{"buffer":0,"byteLength":36}],)"
                           R"("buffers":[{"uri":"mesh%20data.bin","byteLength":36}]})";
    const auto write_positions = [&](float last) {
        const float p[9] = {0, 0, 0, 1, 0, 0, 0, 1, last};
        std::ofstream(dir.path / "mesh data.bin", std::ios::binary)
            .write(reinterpret_cast<const char*>(p), sizeof p);
    };
    write_positions(0);
    const std::string before = scene_hash(gltf);
    EXPECT_EQ(before.rfind("fnv1a64:", 0), 0u);
    EXPECT_EQ(before.size(), 8u + 16u);
    EXPECT_EQ(scene_hash(gltf), before);
    write_positions(1);  // only the external buffer changes
    EXPECT_NE(scene_hash(gltf), before);
    EXPECT_THROW(scene_hash(dir.path / "missing.gltf"), std::runtime_error);
}

}  // namespace
}  // namespace tripla
