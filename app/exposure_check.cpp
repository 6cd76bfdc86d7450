#include "exposure_check.h"

#include <cstdio>

#include "image/exposure.h"

namespace tripla::app {

std::string apply_checked_exposure(std::vector<float>& rgb, double ev) {
    const float peak = brightest_value(rgb);
    apply_exposure(rgb, ev);
    const std::size_t bad = count_nonfinite_pixels(rgb);
    if (bad == 0) return {};
    char why[256];
    if (ev == 0)
        std::snprintf(why, sizeof why, "the render holds %zu pixels that are not finite; nothing written", bad);
    else
        std::snprintf(why, sizeof why,
                      "--exposure %g: %zu of %zu pixels overflow a float once scaled by 2^%g (the brightest "
                      "value, %g, fits up to --exposure %.2f); nothing written",
                      ev, bad, rgb.size() / 3, ev, static_cast<double>(peak), largest_finite_exposure(peak));
    return why;
}

}  // namespace tripla::app
