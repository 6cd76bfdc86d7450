// tripla_gen_env: writes a procedural sun-and-sky HDR environment map, a float32 OpenEXR
// latitude-longitude image in tripla's convention (render/env_map_light.h: +Y up, the image
// centre toward +Z), for `tripla --env FILE`, the peer check and the README. Nothing large
// is committed: the map is made when needed.
//
//   tripla_gen_env -o sky.exr [--width 512] [--height W/2] [--sun-elevation 35]
//       [--sun-azimuth 120] [--sun-radius 1.5] [--sun-radiance 3000] [-f]
//
// The model is deliberately simple (not a physical sky such as Preetham's or Hosek-Wilkie):
// above the horizon a blend from a horizon colour to a zenith colour with the sky
// brightening toward the sun, exp(-angle / 0.25 rad); the sun a disk of uniform radiance;
// below the horizon a constant brown ground. Each texel is the mean of 4 x 4 directions
// spread uniformly in phi and cos theta over it (the texel's solid-angle average, as the
// renderer treats it), so the sun's disk edge is antialiased and its power is right.
// Exit codes: 0 written; 1 the file cannot be written (message names it); 2 bad arguments.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "parse_command_line.h"
#include "image/exr_io.h"
#include "render/env_map_light.h"

namespace {

constexpr double kPi = std::numbers::pi;

struct Sky {
    double sun_x, sun_y, sun_z;  // unit direction toward the sun, map frame
    double cos_sun_radius;
    double sun_radiance;
};

// Radiance arriving from unit direction (x, y, z), linear Rec.709 RGB.
void radiance(const Sky& s, double x, double y, double z, double rgb[3]) {
    if (y < 0.0) {  // ground: a dull brown, lit by the sky
        rgb[0] = 0.20, rgb[1] = 0.16, rgb[2] = 0.12;
        return;
    }
    const double cos_to_sun = x * s.sun_x + y * s.sun_y + z * s.sun_z;
    if (cos_to_sun >= s.cos_sun_radius) {
        // Slightly warm white: the sun seen through the atmosphere.
        rgb[0] = s.sun_radiance * 1.0, rgb[1] = s.sun_radiance * 0.93,
        rgb[2] = s.sun_radiance * 0.82;
        return;
    }
    const double horizon = std::pow(1.0 - y, 4.0);  // 1 at the horizon, 0 at the zenith
    const double angle = std::acos(std::fmax(-1.0, std::fmin(1.0, cos_to_sun)));
    const double glow = 2.0 * std::exp(-angle / 0.25);
    const double zenith[3] = {0.15, 0.30, 0.75}, low[3] = {0.75, 0.82, 0.95},
                 glow_rgb[3] = {1.0, 0.85, 0.6};
    for (int c = 0; c < 3; ++c)
        rgb[c] = zenith[c] + (low[c] - zenith[c]) * horizon + glow * glow_rgb[c];
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "tripla_gen_env: a procedural sun-and-sky environment map (float32 EXR, "
        "latitude-longitude)"};
    std::string output;
    int width = 512, height = 0;
    double elevation = 35, azimuth = 120, sun_radius_deg = 1.5, sun_radiance = 3000;
    bool force = false;
    app.add_option("-o,--output", output, "EXR to write")->required();
    app.add_option("--width", width, "texels around")
        ->check(CLI::Range(2, 16384))
        ->capture_default_str();
    app.add_option("--height", height, "texels from pole to pole (default width / 2)")
        ->check(CLI::Range(1, 8192));
    app.add_option("--sun-elevation", elevation, "degrees above the horizon")
        ->check(CLI::Range(0.0, 90.0))
        ->capture_default_str();
    app.add_option("--sun-azimuth", azimuth,
                   "the sun's longitude in degrees: 0 toward -Z, 90 toward +X (image column u = "
                   "azimuth / 360)")
        ->check(CLI::Range(-360.0, 360.0))
        ->capture_default_str();
    app.add_option("--sun-radius", sun_radius_deg,
                   "angular radius in degrees (the real sun's is 0.27)")
        ->check(CLI::Range(0.05, 20.0))
        ->capture_default_str();
    app.add_option("--sun-radiance", sun_radiance, "radiance of the disk")
        ->check(CLI::Range(0.0, 1e9))
        ->capture_default_str();
    app.add_flag("-f,--force", force, "replace an existing file");
    if (const auto exit_code = tripla::tools::parse_command_line(app, argc, argv, "tripla_gen_env")) return *exit_code;
    if (height == 0) height = width / 2;

    Sky sky{};
    const tripla::Vec3f sun =
        tripla::latlong_direction(azimuth * kPi / 180.0, std::sin(elevation * kPi / 180.0));
    sky.sun_x = static_cast<double>(sun.x), sky.sun_y = static_cast<double>(sun.y),
    sky.sun_z = static_cast<double>(sun.z);
    sky.cos_sun_radius = std::cos(sun_radius_deg * kPi / 180.0);
    sky.sun_radiance = sun_radiance;

    tripla::Image image(width, height, {"R", "G", "B"});
    constexpr int kSub = 4;
    for (int j = 0; j < height; ++j)
        for (int i = 0; i < width; ++i) {
            double sum[3] = {0, 0, 0};
            const double z_top = std::cos(kPi * j / height),
                         z_bottom = std::cos(kPi * (j + 1) / height);
            for (int a = 0; a < kSub; ++a)
                for (int b = 0; b < kSub; ++b) {
                    const double phi = 2.0 * kPi * (i + (a + 0.5) / kSub) / width;
                    const double cos_theta = z_top + (z_bottom - z_top) * (b + 0.5) / kSub;
                    const tripla::Vec3f d = tripla::latlong_direction(phi, cos_theta);
                    double rgb[3];
                    radiance(sky, static_cast<double>(d.x), static_cast<double>(d.y),
                             static_cast<double>(d.z), rgb);
                    for (int c = 0; c < 3; ++c) sum[c] += rgb[c];
                }
            for (int c = 0; c < 3; ++c)
                image.at(i, j, c) = static_cast<float>(sum[c] / (kSub * kSub));
        }
    const std::vector<tripla::ImageAttribute> metadata = {
        {"envmap:convention",
         std::string("tripla latitude-longitude: +Y up, image centre toward +Z")},
        {"sky:sun_elevation_deg", static_cast<float>(elevation)},
        {"sky:sun_azimuth_deg", static_cast<float>(azimuth)},
        {"sky:sun_radius_deg", static_cast<float>(sun_radius_deg)},
        {"sky:sun_radiance", static_cast<float>(sun_radiance)}};
    try {
        tripla::write_exr(output, image, metadata, tripla::ExrPixelType::float32, force);
    } catch (const tripla::ImageIoError& e) {
        std::fprintf(stderr, "tripla_gen_env: %s\n", e.what());
        return 1;
    }
    std::fprintf(stderr, "tripla_gen_env: wrote %s (%d x %d, sun at elevation %g, azimuth %g)\n",
                 output.c_str(), width, height, elevation, azimuth);
    return 0;
}
