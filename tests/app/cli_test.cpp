// `tripla --info`: exit 0 and a summary for a valid scene; for a malformed file one line on
// stderr naming the file and the problem, a non-zero exit, and nothing on stdout.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <variant>

#include "image/exr_io.h"

namespace {

struct CliRun {
    int exit_code;
    std::string out, err;
};

CliRun run(const std::string& args) {
    const auto dir = std::filesystem::temp_directory_path();
    const auto out = dir / ("tripla_cli_out_" + std::to_string(getpid()));
    const auto err = dir / ("tripla_cli_err_" + std::to_string(getpid()));
    const std::string cmd = std::string("'") + TRIPLA_APP + "' " + args + " >'" + out.string() +
                            "' 2>'" + err.string() + "'";
    const int status = std::system(cmd.c_str());
    const auto slurp = [](const std::filesystem::path& p) {
        std::ifstream in(p);
        return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    };
    CliRun r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
    std::filesystem::remove(out);
    std::filesystem::remove(err);
    return r;
}

TEST(CliInfo, SummarisesTheCornellBox) {
    const CliRun r = run("--info '" TRIPLA_SOURCE_DIR "/scenes/cornell-box.gltf'");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("triangles:  32 (0 degenerate"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("lights:     2 emissive triangles"), std::string::npos) << r.out;
    EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(CliInfo, MalformedFileGivesOneLineAndNonZeroExit) {
    const auto file = std::filesystem::temp_directory_path() /
                      ("tripla_cli_bad_" + std::to_string(getpid()) + ".gltf");
    {
        std::ofstream f(file);
        f << "{\"asset\": {\"version\": \"2.0\"}, \"scenes\": [{\"nodes\": [5]}]}";
    }
    const CliRun r = run("--info '" + file.string() + "'");
    std::filesystem::remove(file);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_EQ(r.err, "tripla: " + file.string() +
                         ": scene 0 refers to node 5, but the file has 0 nodes\n");
}

TEST(CliInfo, BadNormalMapAndTransmissionFieldsGiveOneLineAndExitOne) {
    const auto file = std::filesystem::temp_directory_path() /
                      ("tripla_cli_bad_material_" + std::to_string(getpid()) + ".gltf");
    const std::pair<const char*, const char*> cases[] = {
        {R"({"normalTexture": {"index": 0, "scale": "strong"}})",
         "wrong type: materials[0].normalTexture.scale must be a number"},
        {R"({"extensions": {"KHR_materials_ior": {"ior": "high"}}})",
         "wrong type: materials[0].extensions.KHR_materials_ior.ior must be a number"},
        {R"({"extensions": {"KHR_materials_volume": {"attenuationColor": [1, 1]}}})",
         "wrong type: materials[0].extensions.KHR_materials_volume.attenuationColor must be an "
         "array of 3 numbers"},
    };
    for (const auto& [material, message] : cases) {
        {
            std::ofstream f(file);
            f << R"({"asset": {"version": "2.0"}, "materials": [)" << material << "]}";
        }
        const CliRun r = run("--info '" + file.string() + "'");
        EXPECT_EQ(r.exit_code, 1) << material;
        EXPECT_TRUE(r.out.empty()) << r.out;
        EXPECT_EQ(r.err, "tripla: " + file.string() + ": " + message + "\n");
    }
    std::filesystem::remove(file);
}

TEST(CliInfo, UnknownCameraIsAnError) {
    const CliRun r = run("--info '" TRIPLA_SOURCE_DIR "/scenes/cornell-box.gltf' --camera nope");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("no camera named 'nope'"), std::string::npos) << r.err;
}

// --exposure 2 multiplies the written radiance by exactly 4 (a power of two: no rounding)
// and records the EV; the AOVs are not scaled.
TEST(CliExposure, ScalesTheWrittenRadianceByTwoToTheEv) {
    const auto dir = std::filesystem::temp_directory_path() / ("tripla_cli_ev_" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    const std::string scene = "'" TRIPLA_SOURCE_DIR "/scenes/cornell-box.gltf' --spp 2 --width 16 --aov albedo";
    ASSERT_EQ(run(scene + " -o '" + (dir / "ev0.exr").string() + "'").exit_code, 0);
    ASSERT_EQ(run(scene + " --exposure 2 -o '" + (dir / "ev2.exr").string() + "'").exit_code, 0);
    const tripla::ImageFile a = tripla::read_exr(dir / "ev0.exr");
    const tripla::ImageFile b = tripla::read_exr(dir / "ev2.exr");
    ASSERT_EQ(a.image.pixels.size(), b.image.pixels.size());
    const int r = a.image.channel_index("R"), albedo = a.image.channel_index("albedo.R");
    ASSERT_GE(r, 0);
    ASSERT_GE(albedo, 0);
    const std::size_t nc = a.image.channels.size();
    double sum = 0;
    for (std::size_t p = 0; p < a.image.pixels.size() / nc; ++p) {
        EXPECT_EQ(b.image.pixels[p * nc + static_cast<std::size_t>(r)], 4.0f * a.image.pixels[p * nc + static_cast<std::size_t>(r)]);
        EXPECT_EQ(b.image.pixels[p * nc + static_cast<std::size_t>(albedo)], a.image.pixels[p * nc + static_cast<std::size_t>(albedo)]);
        sum += static_cast<double>(a.image.pixels[p * nc + static_cast<std::size_t>(r)]);
    }
    EXPECT_GT(sum, 0.0);  // the comparison saw light, not a black image
    const tripla::ImageAttribute* ev = b.find("tripla:exposure");
    ASSERT_NE(ev, nullptr);
    EXPECT_EQ(std::get<std::string>(ev->value), "0x1p+1");
    std::filesystem::remove_all(dir);
}

}  // namespace
