#include "cli.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <thread>
#include <vector>

#include "env_option.h"
#include "image/preview.h"
#include "render/integrator_choice.h"
#include "render/render_plan.h"
#include "io/memory_budget.h"

namespace tripla::app {

namespace {

// CLI11's Range reports any unparsable text as "not in range"; these say what is wrong.
const CLI::Validator kWholeNumber(
    [](std::string& s) {
        if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos)
            return "'" + s + "' is not a whole number";
        return std::string();
    },
    "WHOLE");

// Every option that becomes a float or a double goes through this one check: a number,
// finite as a float (1e39 overflows to inf), and within its bounds. CLI11's Range and
// NonNegativeNumber are not enough: NaN compares false with every bound, so they let it
// through.
struct FloatBounds {
    double low = 0;
    bool low_inclusive = true;
    double high = static_cast<double>(std::numeric_limits<float>::max());
    const char* noun = "number";  ///< "'x' is not a finite <noun>..."
};

CLI::Validator finite_float(FloatBounds b) {
    return CLI::Validator(
        [b](std::string& s) {
            char* end = nullptr;
            const double v = std::strtod(s.c_str(), &end);
            if (s.empty() || end != s.c_str() + s.size()) return "'" + s + "' is not a " + b.noun;
            if (!std::isfinite(v) || std::abs(v) > static_cast<double>(std::numeric_limits<float>::max()))
                return "'" + s + "' is not a finite " + b.noun + " that fits a float (max 3.4e38)";
            char bounds[96];
            if (b.high < static_cast<double>(std::numeric_limits<float>::max()))
                std::snprintf(bounds, sizeof bounds, "in [%g, %g]", b.low, b.high);
            else
                std::snprintf(bounds, sizeof bounds, "%s %g", b.low_inclusive ? ">=" : ">", b.low);
            if (!(b.low_inclusive ? v >= b.low : v > b.low) || !(v <= b.high))
                return "'" + s + "' must be " + bounds;
            return std::string();
        },
        "");
}

}  // namespace

std::string default_scene_path() { return TRIPLA_SCENES_DIR "/cornell-box.gltf"; }

std::optional<CliOptions> parse_cli(int argc, char** argv, int& exit_code) {
    CliOptions o;
    RenderOptions& r = o.render;
    CLI::App app{"tripla: a path tracer built on the three-plane ray-triangle test.\n"
                 "Renders a glTF 2.0 scene to an EXR image (linear RGB), with a timing report."};
    app.set_version_flag("--version", "tripla 0.1.0");
    app.add_option("scene", o.scene, "glTF 2.0 scene (.gltf or .glb); default: " + default_scene_path())
        ->check(CLI::ExistingFile);
    app.add_option("-o,--output", o.output, "output EXR (default: <scene name>.exr)");
    std::string isect(isect_name(r.isect));
    std::vector<std::string> isect_values;
    for (const IsectKind k : isect_kinds()) isect_values.emplace_back(isect_name(k));
    app.add_option("--isect", isect, "ray-triangle test: " + isect_help())
        ->check(CLI::IsMember(isect_values))
        ->capture_default_str();
    app.add_option("--spp", r.spp, "samples per pixel")
        ->check(kWholeNumber)
        ->check(CLI::Range(1u, 1u << 24))
        ->capture_default_str();
    app.add_option("--width", r.width, "image width in pixels (default 640)")
        ->check(kWholeNumber)
        ->check(CLI::Range(1u, tripla::kMaxImageSide));
    app.add_option("--height", r.height, "image height (default: from the camera's aspect ratio, else 3/4 of the width)")
        ->check(kWholeNumber)
        ->check(CLI::Range(1u, tripla::kMaxImageSide));
    app.add_option("--max-depth", r.max_depth, "bounces after the camera (1 = direct light only)")
        ->check(kWholeNumber)
        ->check(CLI::Range(1u, 1024u))
        ->capture_default_str();
    app.add_option("--threads", r.threads,
                   "worker threads (default: all hardware threads; more than the hardware has are "
                   "reduced to that)")
        ->check(kWholeNumber)
        ->check(CLI::Range(1u, 1024u));
    app.add_option("--seed", r.seed, "seed of the sample sequence")->check(kWholeNumber)->capture_default_str();
    std::string max_memory;
    const std::string memory_help =
        "refuse inputs whose estimated memory exceeds this many bytes (suffix K, M, G, T; "
        "default 3/4 of physical memory, here " + format_bytes(default_memory_limit()) + ")";
    app.add_option("--max-memory", max_memory, memory_help)->type_name("BYTES");
    app.add_option("--camera", r.camera, "camera index or name (default: the first camera; "
                                         "without one, the scene is framed automatically)");
    app.add_option("--report", o.report, "write the timing report (JSON) here");
    std::vector<std::string> aovs;
    app.add_option("--aov", aovs, "extra EXR channels: albedo,normal,depth")
        ->delimiter(',')
        ->check(CLI::IsMember({"albedo", "normal", "depth"}));
    app.add_option("--preview", o.preview,
                   "also write an 8-bit sRGB preview (clamped, no tone mapping), as PNG, JPEG or TIFF by "
                   "the name's extension");
    app.add_option("--time-limit", r.time_limit_s, "stop after the sample pass running at this many seconds")
        ->check(finite_float({.low = 0, .low_inclusive = false}));
    std::string env;
    const CLI::Validator env_component = finite_float({});
    app.add_option("--env", env,
                   "environment: a constant radiance R,G,B (default 0,0,0), or an HDR latitude-longitude map "
                   "(.exr or .hdr; OpenEXR's convention: +Y up, the image centre toward +Z)")
        ->type_name("R,G,B|FILE")
        ->check(CLI::Validator(
            [env_component](std::string& s) { return check_env_value(s, [&](std::string& c) { return env_component(c); }); },
            ""));
    app.add_option("--env-rotate", r.environment_rotate_deg,
                   "turn the environment map about +Y by this many degrees (right-handed)")
        ->type_name("DEG")
        ->check(finite_float({.low = -1e6, .high = 1e6, .noun = "angle in degrees"}));
    app.add_option("--env-scale", r.environment_scale, "multiply the environment's radiance by this factor")
        ->check(finite_float({}))
        ->capture_default_str();
    std::string light_units(light_units_name(o.light_units));
    app.add_option("--light-units", light_units, light_units_help())
        ->check(CLI::IsMember({std::string(light_units_name(LightUnits::photometric)),
                               std::string(light_units_name(LightUnits::radiometric)),
                               std::string(light_units_name(LightUnits::blender_raw))}))
        ->capture_default_str();
    std::string shading(shading_convention_name(o.shading));
    app.add_option("--shading", shading, shading_convention_help())
        ->check(CLI::IsMember({std::string(shading_convention_name(ShadingConvention::gltf)),
                               std::string(shading_convention_name(ShadingConvention::cycles))}))
        ->capture_default_str();
    // |EV| <= 64: 2^64 is far beyond any display scale and keeps 2^EV finite in float.
    app.add_option("--exposure", o.exposure_ev,
                   "display exposure in stops: the written image (EXR radiance and PNG preview, not the "
                   "AOVs) is multiplied by 2^EV; +1 doubles, -1 halves")
        ->type_name("EV")
        ->check(finite_float({.low = -64, .high = 64}))
        ->capture_default_str();
    std::string instancing = "auto";
    app.add_option("--instancing", instancing,
                   "meshes drawn by several nodes: auto = stored once and traced through a two-level BVH "
                   "(unless emissive), off = copied per node into one flattened BVH")
        ->check(CLI::IsMember({std::string("auto"), std::string("off")}))
        ->capture_default_str();
    std::string bvh_quality = "fast";
    app.add_option("--bvh-quality", bvh_quality,
                   "BVH build: fast, or high = with spatial splits (up to 30 % more references; a slower build "
                   "and faster tracing on long, overlapping triangles, e.g. CAD models)")
        ->check(CLI::IsMember({std::string("fast"), std::string("high")}))
        ->capture_default_str();
    std::string integrator(integrator_name(r.integrator));
    app.add_option("--integrator", integrator,
                   "path = one path at a time; batched = a stream of paths per thread, shaded 8 at a time; "
                   "auto = batched where it was measured faster for the scene's materials (every BSDF "
                   "class so far), else path. The same image either way")
        ->check(CLI::IsMember({std::string(integrator_name(IntegratorKind::automatic)),
                               std::string(integrator_name(IntegratorKind::path)),
                               std::string(integrator_name(IntegratorKind::batched))}))
        ->capture_default_str();
    std::string light_pick = "auto";
    app.add_option("--light-pick", light_pick,
                   "how next-event estimation picks a light: auto = a light BVH where its pick differs enough from "
                   "the power pick to pay, alias = by power (one CDF over the lights in mesh order), bvh = by power, orientation and distance from a light BVH")
        ->check(CLI::IsMember({std::string("auto"), std::string("alias"), std::string("bvh")}))
        ->capture_default_str();
    app.add_flag("--info", o.info, "print a summary of the scene and exit");
    app.add_flag("-f,--force", o.force, "replace existing output files (default: refuse)");
    std::vector<std::uint32_t> crop, sample_range;
    app.add_option("--crop", crop,
                   "render only the pixels x0 <= x < x1, y0 <= y < y1 of the full image (a part of a split "
                   "render; the EXR's data window places it)")
        ->delimiter(',')
        ->expected(4)
        ->type_name("x0,y0,x1,y1");
    app.add_option("--sample-range", sample_range,
                   "take only the samples first .. first+count-1 of the --spp per pixel (a part of a split "
                   "render; tripla merge weights parts by their counts)")
        ->delimiter(',')
        ->expected(2)
        ->type_name("first,count");

    MergeOptions m;
    CLI::App* merge = app.add_subcommand(
        "merge", "Combine the parts of a split render (--crop, --sample-range) into the whole image.\n"
                 "Refuses parts of different renders, overlapping parts and missing coverage.");
    merge->add_option("parts", m.parts, "the parts' EXR files")->required()->check(CLI::ExistingFile);
    merge->add_option("-o,--output", m.output, "output EXR")->required();
    merge->add_option("--report", m.report, "write the merged timing report (JSON) here");
    merge->add_flag("-f,--force", m.force, "replace an existing output (default: refuse)");
    std::string merge_max_memory;
    merge->add_option("--max-memory", merge_max_memory, memory_help)->type_name("BYTES");

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        exit_code = app.exit(e);
        return std::nullopt;
    } catch (const CLI::CallForAllHelp& e) {
        exit_code = app.exit(e);
        return std::nullopt;
    } catch (const CLI::Success& e) {  // --version
        exit_code = app.exit(e);
        return std::nullopt;
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "tripla: %s (see tripla --help)\n", e.what());
        exit_code = 2;
        return std::nullopt;
    }
    const auto memory_limit = [&](const std::string& text, std::uint64_t& bytes) {
        bytes = default_memory_limit();
        if (text.empty() || parse_byte_size(text, bytes)) return true;
        std::fprintf(stderr, "tripla: --max-memory %s: not a size (e.g. 512M, 8G) (see tripla --help)\n",
                     text.c_str());
        exit_code = 2;
        return false;
    };
    if (merge->parsed()) {
        if (!memory_limit(merge_max_memory, m.max_memory)) return std::nullopt;
        if (std::filesystem::path(m.output).extension() != ".exr") {
            std::fprintf(stderr, "tripla: merge --output %s: the image is written as OpenEXR, name it .exr\n",
                         m.output.c_str());
            exit_code = 2;
            return std::nullopt;
        }
        o.merge = m;
        exit_code = 0;
        return o;
    }
    if (!memory_limit(max_memory, o.max_memory)) return std::nullopt;
    // TBB warns over several lines when asked for more threads than the machine has, and the
    // extra threads would only time-slice: reduce to the hardware, in one line.
    if (const unsigned hw = std::thread::hardware_concurrency(); hw > 0 && r.threads > hw) {
        std::fprintf(stderr, "tripla: --threads %u: this machine has %u hardware threads; using %u\n",
                     r.threads, hw, hw);
        r.threads = hw;
    }
    r.isect = *parse_isect(isect);
    r.integrator = *parse_integrator(integrator);
    o.light_units = *parse_light_units(light_units);
    o.instancing = instancing == "off" ? Instancing::flatten : Instancing::automatic;
    r.bvh_quality = bvh_quality == "high" ? BvhQuality::high : BvhQuality::fast;
    r.light_pick = light_pick == "alias" ? LightPick::power
                   : light_pick == "bvh" ? LightPick::light_bvh
                                         : LightPick::automatic;
    o.shading = *parse_shading_convention(shading);
    if (crop.size() == 4) r.crop = PixelRegion{crop[0], crop[1], crop[2], crop[3]};
    if (sample_range.size() == 2) {
        r.sample_first = sample_range[0];
        r.sample_count = sample_range[1];
        if (r.sample_count == 0) {
            std::fprintf(stderr, "tripla: --sample-range %u,0: take at least one sample\n", r.sample_first);
            exit_code = 2;
            return std::nullopt;
        }
    }
    // plan_render (render/render_plan.h) checks the crop and the range once the scene is loaded:
    // the image size may come from its camera.
    if (!env.empty()) apply_env_value(env, r, o.env_file);
    // Each value fits a float, their product may not: an infinite radiance would be dropped
    // by the film as a non-finite sample, leaving no environment at all. A map's texels are
    // checked against the scale where it is loaded (app/env_option.h).
    if (o.env_file.empty() && !is_finite(r.environment * r.environment_scale)) {
        std::fprintf(stderr,
                     "tripla: --env %s --env-scale %g: the scaled radiance overflows a float (max 3.4e38)\n",
                     env.c_str(), static_cast<double>(r.environment_scale));
        exit_code = 2;
        return std::nullopt;
    }
    for (const std::string& a : aovs) {
        r.aovs.albedo = r.aovs.albedo || a == "albedo";
        r.aovs.normal = r.aovs.normal || a == "normal";
        r.aovs.depth = r.aovs.depth || a == "depth";
    }
    if (o.scene.empty()) o.scene = default_scene_path();
    if (o.output.empty()) o.output = std::filesystem::path(o.scene).stem().string() + ".exr";
    if (std::filesystem::path(o.output).extension() != ".exr") {
        std::fprintf(stderr, "tripla: --output %s: the image is written as OpenEXR, name it .exr\n", o.output.c_str());
        exit_code = 2;
        return std::nullopt;
    }
    if (!o.preview.empty() && !is_preview_format(o.preview)) {
        std::string names;
        const auto extensions = preview_extensions();
        for (std::size_t k = 0; k < extensions.size(); ++k)
            names += (k == 0 ? "" : k + 1 == extensions.size() ? " or " : ", ") + std::string(extensions[k]);
        std::fprintf(stderr,
                     "tripla: --preview %s: the preview is an 8-bit sRGB image: name it %s (the linear image "
                     "is --output)\n",
                     o.preview.c_str(), names.c_str());
        exit_code = 2;
        return std::nullopt;
    }
    exit_code = 0;
    return o;
}

}  // namespace tripla::app
