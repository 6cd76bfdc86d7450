#include "image/box_downsample.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace tripla {

Image box_downsample(const Image& in, int block) {
    if (block < 1) throw std::invalid_argument("box_downsample: block must be >= 1");
    if (in.width <= 0 || in.height <= 0 || in.channels.empty())
        throw std::invalid_argument("box_downsample: empty image");
    const int w = (in.width + block - 1) / block, h = (in.height + block - 1) / block;
    Image out(w, h, in.channels);
    const int nc = in.channel_count();
    std::vector<double> sum(static_cast<std::size_t>(nc));
    for (int by = 0; by < h; ++by) {
        for (int bx = 0; bx < w; ++bx) {
            std::fill(sum.begin(), sum.end(), 0.0);
            const int x1 = std::min(in.width, (bx + 1) * block);
            const int y1 = std::min(in.height, (by + 1) * block);
            for (int y = by * block; y < y1; ++y)
                for (int x = bx * block; x < x1; ++x)
                    for (int c = 0; c < nc; ++c)
                        sum[static_cast<std::size_t>(c)] += static_cast<double>(in.at(x, y, c));
            const double n = static_cast<double>((x1 - bx * block) * (y1 - by * block));
            for (int c = 0; c < nc; ++c)
                out.at(bx, by, c) = static_cast<float>(sum[static_cast<std::size_t>(c)] / n);
        }
    }
    return out;
}

}  // namespace tripla
