#pragma once
/// Image: a float image with named channels, interleaved, rows from the top. The one
/// buffer type of core/image: exr_io reads and writes it, and
/// image_metrics compares two of them. Values only; const access is thread safe.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace tripla {

struct Image {
    int width = 0, height = 0;
    std::vector<std::string> channels;  // e.g. "R", "G", "B", "albedo.R", "N.X", "Z"
    std::vector<float> pixels;          // width * height * channels.size()

    Image() = default;
    Image(int w, int h, std::vector<std::string> names)
        : width(w), height(h), channels(std::move(names)),
          pixels(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * channels.size(),
                 0.0f) {}

    int channel_count() const noexcept { return static_cast<int>(channels.size()); }
    std::size_t index(int x, int y, int c) const noexcept {
        return (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                static_cast<std::size_t>(x)) *
                   channels.size() +
               static_cast<std::size_t>(c);
    }
    float& at(int x, int y, int c) noexcept { return pixels[index(x, y, c)]; }
    float at(int x, int y, int c) const noexcept { return pixels[index(x, y, c)]; }
    /// Index of the channel with this name, or -1.
    int channel_index(std::string_view name) const noexcept {
        for (std::size_t i = 0; i < channels.size(); ++i)
            if (channels[i] == name) return static_cast<int>(i);
        return -1;
    }
};

}  // namespace tripla
