#pragma once
/// Render options for the render tests' small images: a size, samples, threads and a seed,
/// everything else the defaults.
#include <cstdint>

#include "render/render_options.h"

namespace tripla::test {

inline RenderOptions small_render(std::uint32_t width, std::uint32_t height, std::uint32_t spp,
                                  std::uint32_t threads, std::uint32_t seed) {
    RenderOptions o;
    o.width = width;
    o.height = height;
    o.spp = spp;
    o.threads = threads;
    o.seed = seed;
    return o;
}

}  // namespace tripla::test
