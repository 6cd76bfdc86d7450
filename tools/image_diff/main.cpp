// tripla_image_diff: compares a test image with a reference (any format OpenImageIO reads,
// normally EXR) using core/image/image_metrics, the same functions as the regression tests.
//
//   tripla_image_diff TEST REFERENCE [--error-png out.png] [--error-scale E]
//       [--channels R,G,B] [--epsilon 1e-2] [--pixel-threshold 0.05] [--absolute]
//       [--block N] [--max-rel-mse X] [--max-block-rel-mse X] [--max-mean-ratio X]
//       [--max-abs-error X] [--max-fraction-over X] [--allow-nonfinite] [-f]
//
// Prints rel_mse, mean and max absolute error (and where), the per-channel ratio of image
// means, and the fraction of pixels whose error exceeds --pixel-threshold; with --block N
// also rel_mse of N x N block means (core/image/box_downsample.h). Each --max-* option is a
// threshold that the comparison must not exceed.
//
// Exit codes: 0 the images compare within every given threshold; 1 a threshold is exceeded,
// a pixel is NaN or Inf in either image (unless --allow-nonfinite), the images differ in
// size or channels, or a file cannot be read or written (the message names the file);
// 2 a bad command line.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "parse_command_line.h"
#include "image/box_downsample.h"
#include "image/exr_io.h"
#include "image/image_metrics.h"

namespace {

struct Args {
    std::string test, reference, error_png;
    std::vector<std::string> channels;
    double error_scale = 0;  // 0: 4 x pixel threshold
    double epsilon = 1e-2, pixel_threshold = 0.05;
    bool absolute = false, allow_nonfinite = false, force = false;
    int block = 0;
    std::optional<double> max_rel_mse, max_block_rel_mse, max_mean_ratio, max_abs_error,
        max_fraction_over;
};

// The named channels of `image`, in the order given; throws std::invalid_argument naming
// `file` and the missing channel.
tripla::Image select_channels(const tripla::Image& image, const std::vector<std::string>& names,
                              const std::string& file) {
    std::vector<int> index;
    for (const std::string& n : names) {
        const int i = image.channel_index(n);
        if (i < 0) throw std::invalid_argument(file + ": has no channel " + n);
        index.push_back(i);
    }
    tripla::Image out(image.width, image.height, names);
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
            for (std::size_t c = 0; c < index.size(); ++c)
                out.at(x, y, static_cast<int>(c)) = image.at(x, y, index[c]);
    return out;
}

std::string join(const std::vector<std::string>& names) {
    std::string s;
    for (const std::string& n : names) s += (s.empty() ? "" : ",") + n;
    return s;
}

int run(const Args& a) {
    tripla::Image test, reference;
    try {
        test = tripla::read_exr(a.test).image;
        reference = tripla::read_exr(a.reference).image;
    } catch (const tripla::ImageIoError& e) {
        std::fprintf(stderr, "tripla_image_diff: %s\n", e.what());
        return 1;
    }
    try {
        if (!a.channels.empty()) {
            test = select_channels(test, a.channels, a.test);
            reference = select_channels(reference, a.channels, a.reference);
        }
        if (test.width != reference.width || test.height != reference.height) {
            std::fprintf(stderr, "tripla_image_diff: size mismatch: %s is %dx%d, %s is %dx%d\n",
                         a.test.c_str(), test.width, test.height, a.reference.c_str(),
                         reference.width, reference.height);
            return 1;
        }
        if (test.channels != reference.channels) {
            std::fprintf(stderr,
                         "tripla_image_diff: channel mismatch: %s has %s, %s has %s (use --channels)\n",
                         a.test.c_str(), join(test.channels).c_str(), a.reference.c_str(),
                         join(reference.channels).c_str());
            return 1;
        }
    } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "tripla_image_diff: %s\n", e.what());
        return 1;
    }

    tripla::ImageDiffOptions o;
    o.epsilon = a.epsilon;
    o.threshold = a.pixel_threshold;
    o.pixel_error = a.absolute ? tripla::PixelErrorKind::absolute : tripla::PixelErrorKind::relative;
    const tripla::ImageDiff d = tripla::compare_images(test, reference, o);
    std::printf("size             %dx%d, channels %s\n", test.width, test.height,
                join(test.channels).c_str());
    std::printf("rel_mse          %.6e  (epsilon %g)\n", d.rel_mse, a.epsilon);
    std::printf("mean_abs_error   %.6e\n", d.mean_abs_error);
    std::printf("max_abs_error    %.6e  at (%d, %d) channel %s\n", d.max_abs_error, d.max_x,
                d.max_y, d.max_channel >= 0 ? test.channels[static_cast<std::size_t>(d.max_channel)].c_str() : "-");
    double worst_ratio = 0;
    for (std::size_t c = 0; c < d.mean_ratio.size(); ++c) {
        std::printf("mean_ratio %-6s %.6f\n", test.channels[c].c_str(), d.mean_ratio[c]);
        worst_ratio = std::max(worst_ratio, std::isfinite(d.mean_ratio[c])
                                                ? std::abs(d.mean_ratio[c] - 1.0)
                                                : HUGE_VAL);
    }
    std::printf("fraction_over    %.6f  (%s pixel error > %g)\n", d.fraction_over_threshold,
                a.absolute ? "absolute" : "relative", a.pixel_threshold);
    std::printf("nonfinite_pixels %zu of %zu\n", d.nonfinite_pixels,
                d.nonfinite_pixels + d.compared_pixels);
    double block_rel_mse = 0;
    if (a.block > 0) {
        block_rel_mse = tripla::rel_mse(tripla::box_downsample(test, a.block),
                                        tripla::box_downsample(reference, a.block), a.epsilon);
        std::printf("block_rel_mse    %.6e  (%dx%d block means)\n", block_rel_mse, a.block, a.block);
    }

    if (!a.error_png.empty()) {
        const double scale = a.error_scale > 0 ? a.error_scale : 4 * a.pixel_threshold;
        try {
            tripla::write_png_preview(a.error_png,
                                      tripla::false_colour_error(test, reference, scale, o),
                                      a.force);
        } catch (const tripla::ImageIoError& e) {
            std::fprintf(stderr, "tripla_image_diff: %s\n", e.what());
            return 1;
        }
        std::printf("error image      %s  (white at %s pixel error %g)\n", a.error_png.c_str(),
                    a.absolute ? "absolute" : "relative", scale);
    }

    int exceeded = 0;
    const auto check = [&](const char* what, double value, const std::optional<double>& limit) {
        if (limit && !(value <= *limit)) {  // !(<=): NaN exceeds every threshold
            std::printf("FAIL %s %.6e > %.6e\n", what, value, *limit);
            ++exceeded;
        }
    };
    check("rel_mse", d.rel_mse, a.max_rel_mse);
    check("block_rel_mse", block_rel_mse, a.max_block_rel_mse);
    check("mean_ratio |ratio - 1|", worst_ratio, a.max_mean_ratio);
    check("max_abs_error", d.max_abs_error, a.max_abs_error);
    check("fraction_over", d.fraction_over_threshold, a.max_fraction_over);
    if (d.nonfinite_pixels > 0 && !a.allow_nonfinite) {
        std::printf("FAIL %zu non-finite pixels (--allow-nonfinite to ignore them)\n",
                    d.nonfinite_pixels);
        ++exceeded;
    }
    return exceeded ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Compares a test image with a reference (tripla's image metrics)"};
    Args a;
    app.add_option("test", a.test, "image to check")->required();
    app.add_option("reference", a.reference, "reference image")->required();
    app.add_option("--error-png", a.error_png, "write a false-colour picture of the pixel error");
    app.add_option("--error-scale", a.error_scale,
                   "pixel error shown white in the error picture (default: 4 x --pixel-threshold)")
        ->check(CLI::PositiveNumber);
    app.add_option("--channels", a.channels, "compare only these channels, e.g. R,G,B")
        ->delimiter(',');
    app.add_option("--epsilon", a.epsilon, "regulariser of the relative errors")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    app.add_option("--pixel-threshold", a.pixel_threshold, "pixel error counted by fraction_over")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    app.add_flag("--absolute", a.absolute, "pixel error is max |t - r| instead of relative");
    app.add_option("--block", a.block, "also compare N x N block means (rel_mse)")
        ->check(CLI::Range(1, 1 << 15));
    app.add_option("--max-rel-mse", a.max_rel_mse, "fail above this rel_mse")
        ->check(CLI::NonNegativeNumber);
    app.add_option("--max-block-rel-mse", a.max_block_rel_mse, "fail above this block rel_mse")
        ->check(CLI::NonNegativeNumber)
        ->needs("--block");
    app.add_option("--max-mean-ratio", a.max_mean_ratio,
                   "fail when a channel's mean ratio differs from 1 by more")
        ->check(CLI::NonNegativeNumber);
    app.add_option("--max-abs-error", a.max_abs_error, "fail above this max absolute error")
        ->check(CLI::NonNegativeNumber);
    app.add_option("--max-fraction-over", a.max_fraction_over,
                   "fail when more pixels than this fraction exceed --pixel-threshold")
        ->check(CLI::Range(0.0, 1.0));
    app.add_flag("--allow-nonfinite", a.allow_nonfinite, "do not fail on NaN/Inf pixels");
    app.add_flag("-f,--force", a.force, "replace an existing --error-png");
    if (const auto exit_code = tripla::tools::parse_command_line(app, argc, argv, "tripla_image_diff")) return *exit_code;
    return run(a);
}
