// --light-units: the file's KHR_lights_punctual numbers converted as Blender 3.4's glTF
// importer reads them (scene/light_units.h).
#include "scene/light_units.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "gltf_test_util.h"

namespace tripla {
namespace {

using test::TestGltf;

// A square lit by one light of each type, every intensity 683.
TestGltf three_lights() {
    TestGltf g;
    g.doc["extensionsUsed"] = {"KHR_lights_punctual"};
    g.doc["extensions"] = {{"KHR_lights_punctual",
                            {{"lights",
                              {{{"type", "point"}, {"intensity", 683}},
                               {{"type", "spot"}, {"intensity", 683}, {"spot", {{"outerConeAngle", 0.5}}}},
                               {{"type", "directional"}, {"intensity", 683}}}}}}};
    g.root({{"mesh", g.mesh_of(test::kSquare, {0, 1, 2})}});
    for (int i = 0; i < 3; ++i) g.root({{"extensions", {{"KHR_lights_punctual", {{"light", i}}}}}});
    return g;
}

TEST(LightUnits, PhotometricDividesCandelaAndLuxBy683) {
    const Scene s = three_lights().load();
    ASSERT_EQ(s.lights.size(), 3u);
    for (const PunctualLight& l : s.lights) {
        EXPECT_EQ(l.file_intensity, 683.0);
        EXPECT_EQ(l.intensity, 1.0f);  // 683 cd = 1 W/sr, 683 lx = 1 W/m²
    }
    EXPECT_EQ(s.light_units, LightUnits::photometric);
}

TEST(LightUnits, RadiometricKeepsTheNumber) {
    LoadOptions o;
    o.light_units = LightUnits::radiometric;
    const Scene s = three_lights().load(o);
    for (const PunctualLight& l : s.lights) EXPECT_EQ(l.intensity, 683.0f);
}

TEST(LightUnits, BlenderRawReadsPointAndSpotAsPower) {
    LoadOptions o;
    o.light_units = LightUnits::blender_raw;
    const Scene s = three_lights().load(o);
    const auto per_sr = static_cast<float>(683.0 / (4.0 * std::numbers::pi));
    EXPECT_EQ(s.lights[0].intensity, per_sr);
    EXPECT_EQ(s.lights[1].intensity, per_sr);
    EXPECT_EQ(s.lights[2].intensity, 683.0f);  // a sun stays W/m²
}

// Blender 3.4's exporter in its three lighting modes, for a point light of power P W and a
// sun of S W/m² (io_scene_gltf2, gather_lights: SPEC writes P/4π·683 cd and S lx, COMPAT
// P/4π and S, RAW P and S). Read back with the matching mode, the point light has
// Cycles' radiant intensity P/4π; the sun has what Blender's importer gives it.
TEST(LightUnits, BlenderExportsReadBackAsCyclesIntensity) {
    const double power = 1000, inv_4pi = 1.0 / (4.0 * std::numbers::pi);
    const double cycles_intensity = power * inv_4pi;
    EXPECT_NEAR(power * inv_4pi * 683 * radiometric_scale(LightUnits::photometric, PunctualLight::Type::point),
                cycles_intensity, 1e-12 * cycles_intensity);
    EXPECT_NEAR(power * inv_4pi * radiometric_scale(LightUnits::radiometric, PunctualLight::Type::spot),
                cycles_intensity, 1e-12 * cycles_intensity);
    EXPECT_NEAR(power * radiometric_scale(LightUnits::blender_raw, PunctualLight::Type::point),
                cycles_intensity, 1e-12 * cycles_intensity);
    EXPECT_EQ(radiometric_scale(LightUnits::photometric, PunctualLight::Type::directional), 1.0 / 683.0);
    EXPECT_EQ(radiometric_scale(LightUnits::radiometric, PunctualLight::Type::directional), 1.0);
    EXPECT_EQ(radiometric_scale(LightUnits::blender_raw, PunctualLight::Type::directional), 1.0);
}

TEST(LightUnits, NamesRoundTrip) {
    for (const LightUnits u : {LightUnits::photometric, LightUnits::radiometric, LightUnits::blender_raw})
        EXPECT_EQ(parse_light_units(light_units_name(u)), u);
    EXPECT_FALSE(parse_light_units("candela").has_value());
}

// --shading (scene/shading_convention.h): the load stores the choice in each material and
// spot, the default material included.
TEST(ShadingConvention, CyclesSetsBurleyDiffuseAndCyclesSpots) {
    const Scene g = three_lights().load();
    EXPECT_EQ(g.shading, ShadingConvention::gltf);
    ASSERT_FALSE(g.materials.empty());
    for (const Material& m : g.materials) EXPECT_EQ(m.diffuse_model, DiffuseModel::gltf_lambert);
    EXPECT_EQ(g.lights[1].spot_falloff, SpotFalloff::gltf);
    LoadOptions o;
    o.shading = ShadingConvention::cycles;
    const Scene c = three_lights().load(o);
    EXPECT_EQ(c.shading, ShadingConvention::cycles);
    for (const Material& m : c.materials) EXPECT_EQ(m.diffuse_model, DiffuseModel::burley);
    for (const PunctualLight& l : c.lights) EXPECT_EQ(l.spot_falloff, SpotFalloff::cycles);
    for (const ShadingConvention v : {ShadingConvention::gltf, ShadingConvention::cycles})
        EXPECT_EQ(parse_shading_convention(shading_convention_name(v)), v);
    EXPECT_FALSE(parse_shading_convention("blender").has_value());
}

TEST(ShadingConvention, CyclesMakesGlassWithoutAVolumeSolid) {
    // KHR_materials_transmission without KHR_materials_volume: thin-walled by the
    // extension's rule, a solid as Blender imports it; a volume's own thickness is kept.
    TestGltf g;
    g.doc["extensionsUsed"] = {"KHR_materials_transmission", "KHR_materials_volume"};
    g.doc["materials"] = {{{"extensions", {{"KHR_materials_transmission", {{"transmissionFactor", 1}}}}}},
                          {{"extensions", {{"KHR_materials_transmission", {{"transmissionFactor", 1}}},
                                           {"KHR_materials_volume", {{"thicknessFactor", 0.25}}}}}}};
    const int pos = g.positions(test::kSquare), idx = g.indices({0, 1, 2});
    for (int m = 0; m < 2; ++m)
        g.root({{"mesh", g.mesh({{"attributes", {{"POSITION", pos}}}, {"indices", idx}, {"material", m}})}});
    const Scene a = g.load();
    EXPECT_TRUE(a.materials[0].thin_walled());
    EXPECT_EQ(a.materials[1].thickness, 0.25f);
    LoadOptions o;
    o.shading = ShadingConvention::cycles;
    const Scene c = g.load(o);
    EXPECT_FALSE(c.materials[0].thin_walled());
    EXPECT_EQ(c.materials[1].thickness, 0.25f);
    EXPECT_EQ(c.materials[0].attenuation_distance, INFINITY);
}

}  // namespace
}  // namespace tripla
