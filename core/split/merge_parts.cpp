#include "split/merge_parts.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "io/message_text.h"

namespace tripla {
namespace {

std::string range_text(std::uint64_t first, std::uint64_t end) {
    return "[" + std::to_string(first) + ", " + std::to_string(end) + ")";
}

std::string samples_text(const PartInfo& p) {
    return range_text(p.sample_first, static_cast<std::uint64_t>(p.sample_first) + p.sample_count);
}

std::string region_text(const PixelRegion& r) {
    return "x " + range_text(r.x0, r.x1) + " y " + range_text(r.y0, r.y1);
}

/// The channels a merge compares and writes: all but Z.hits, which only weights Z.
std::vector<std::string> merged_channels(const Image& image) {
    std::vector<std::string> names;
    for (const std::string& c : image.channels)
        if (c != depth_hits_channel) names.push_back(c);
    return names;
}

std::string join(const std::vector<std::string>& names) {
    std::string s;
    for (const std::string& n : names) s += (s.empty() ? "" : ",") + printable(n, 40);
    return s;
}

/// Refuses `b` unless it is a part of the same render as `a`.
void check_same_render(const PartInfo& a, const PartInfo& b) {
    const auto differ = [&](const char* what, const std::string& va, const std::string& vb) {
        if (va != vb)
            throw PartError(b.name + ": " + what + " " + printable(vb) + " differs from " + a.name + "'s " + printable(va) +
                            ": parts of different renders cannot be merged");
    };
    differ("scene hash", a.scene_hash, b.scene_hash);
    differ("seed", std::to_string(a.seed), std::to_string(b.seed));
    differ("intersector", a.isect, b.isect);
    differ("resolution", std::to_string(a.width) + " x " + std::to_string(a.height),
           std::to_string(b.width) + " x " + std::to_string(b.height));
    differ("spp", std::to_string(a.spp_total), std::to_string(b.spp_total));
    differ("camera", a.camera, b.camera);
    differ("max depth", std::to_string(a.max_depth), std::to_string(b.max_depth));
    differ("environment", a.environment, b.environment);
    differ("light units", a.light_units, b.light_units);
    differ("shading", a.shading, b.shading);
    differ("exposure", a.exposure, b.exposure);
    differ("instancing", a.instancing, b.instancing);
    differ("bvh quality", a.bvh_quality, b.bvh_quality);
    differ("light pick", a.light_pick, b.light_pick);
}

/// Pixels whose R, G or B is not finite. tripla writes none (app/exposure_check.h), so such
/// a part was damaged or written by an older tripla, whose --exposure could overflow; merged,
/// its pixels would pass into the whole image.
std::size_t nonfinite_radiance_pixels(const Image& image) {
    const int rgb[3] = {image.channel_index("R"), image.channel_index("G"), image.channel_index("B")};
    std::size_t n = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            bool finite = true;
            for (const int c : rgb)
                if (c >= 0) finite = finite && std::isfinite(image.at(x, y, c));
            n += !finite;
        }
    return n;
}

bool overlap(std::uint64_t a0, std::uint64_t a1, std::uint64_t b0, std::uint64_t b1) { return a0 < b1 && b0 < a1; }

/// For the message about a pixel without all its samples: the ranges no part holds there.
std::string missing_samples(const std::vector<PartInfo>& infos, std::uint32_t x, std::uint32_t y, std::uint32_t spp) {
    std::vector<std::pair<std::uint64_t, std::uint64_t>> held;
    for (const PartInfo& p : infos)
        if (x >= p.region.x0 && x < p.region.x1 && y >= p.region.y0 && y < p.region.y1)
            held.emplace_back(p.sample_first, static_cast<std::uint64_t>(p.sample_first) + p.sample_count);
    std::sort(held.begin(), held.end());
    std::string missing;
    std::uint64_t next = 0;
    for (const auto& [first, end] : held) {
        if (first > next) missing += (missing.empty() ? "" : " ") + range_text(next, first);
        next = std::max(next, end);
    }
    if (next < spp) missing += (missing.empty() ? "" : " ") + range_text(next, spp);
    return missing;
}

}  // namespace

MergedRender merge_parts(std::span<const RenderPart> parts) {
    if (parts.empty()) throw PartError("merge: no parts given");
    MergedRender m;
    for (const RenderPart& part : parts) m.parts.push_back(part_info(part));
    const PartInfo& first = m.parts.front();
    const std::vector<std::string> channels = merged_channels(parts.front().image);
    for (std::size_t k = 1; k < parts.size(); ++k) {
        check_same_render(first, m.parts[k]);
        const std::vector<std::string> names = merged_channels(parts[k].image);
        if (names != channels)
            throw PartError(parts[k].name + ": channels " + join(names) + " differ from " + parts.front().name +
                            "'s " + join(channels));
    }
    for (const RenderPart& part : parts)
        if (const std::size_t bad = nonfinite_radiance_pixels(part.image); bad > 0)
            throw PartError(part.name + ": " + std::to_string(bad) +
                            " pixels hold an R, G or B value that is not finite (NaN or inf); tripla "
                            "writes none, so the part is damaged or from an older tripla");
    for (std::size_t a = 0; a < m.parts.size(); ++a)
        for (std::size_t b = a + 1; b < m.parts.size(); ++b) {
            const PartInfo& pa = m.parts[a];
            const PartInfo& pb = m.parts[b];
            const PixelRegion& ra = pa.region;
            const PixelRegion& rb = pb.region;
            if (overlap(ra.x0, ra.x1, rb.x0, rb.x1) && overlap(ra.y0, ra.y1, rb.y0, rb.y1) &&
                overlap(pa.sample_first, static_cast<std::uint64_t>(pa.sample_first) + pa.sample_count,
                        pb.sample_first, static_cast<std::uint64_t>(pb.sample_first) + pb.sample_count)) {
                if (pa.name == pb.name) throw PartError("merge: " + pa.name + " is given twice");
                const PixelRegion both{std::max(ra.x0, rb.x0), std::max(ra.y0, rb.y0), std::min(ra.x1, rb.x1),
                                       std::min(ra.y1, rb.y1)};
                throw PartError("merge: " + pa.name + " and " + pb.name + " overlap: both hold samples of pixels " +
                                region_text(both) + " (" + samples_text(pa) + " and " + samples_text(pb) + ")");
            }
        }

    // Accumulate in double: weights n_k (Z: hits) times each part's float mean.
    const std::uint32_t width = first.width, height = first.height, spp = first.spp_total;
    const std::size_t pixels = static_cast<std::size_t>(width) * height;
    const std::size_t nc = channels.size();
    const int z = [&] {
        for (std::size_t c = 0; c < nc; ++c)
            if (channels[c] == "Z") return static_cast<int>(c);
        return -1;
    }();
    std::vector<double> sum(pixels * nc, 0.0), z_hits(z >= 0 ? pixels : 0, 0.0);
    std::vector<std::uint64_t> samples(pixels, 0);
    std::vector<std::uint32_t> holders(pixels, 0), holder(pixels, 0);
    for (std::size_t k = 0; k < parts.size(); ++k) {
        const Image& img = parts[k].image;
        const PixelRegion& r = m.parts[k].region;
        const double n = m.parts[k].sample_count;
        const int hits_c = img.channel_index(depth_hits_channel);
        std::vector<int> from(nc);
        for (std::size_t c = 0; c < nc; ++c) from[c] = img.channel_index(channels[c]);
        for (std::uint32_t y = r.y0; y < r.y1; ++y)
            for (std::uint32_t x = r.x0; x < r.x1; ++x) {
                const std::size_t p = static_cast<std::size_t>(y) * width + x;
                const int lx = static_cast<int>(x - r.x0), ly = static_cast<int>(y - r.y0);
                samples[p] += m.parts[k].sample_count;
                ++holders[p];
                holder[p] = static_cast<std::uint32_t>(k);
                for (std::size_t c = 0; c < nc; ++c) {
                    const double v = static_cast<double>(img.at(lx, ly, from[c]));
                    if (static_cast<int>(c) != z) {
                        sum[p * nc + c] += n * v;
                    } else if (hits_c >= 0) {  // a part without Z.hits holds every sample, so is alone
                        const double h = static_cast<double>(img.at(lx, ly, hits_c));
                        if (h > 0) sum[p * nc + c] += h * v, z_hits[p] += h;  // h = 0: Z is inf
                    }
                }
            }
    }
    std::size_t incomplete = 0, first_incomplete = 0;
    for (std::size_t p = 0; p < pixels; ++p)
        if (samples[p] != spp && incomplete++ == 0) first_incomplete = p;
    if (incomplete) {
        const auto x = static_cast<std::uint32_t>(first_incomplete % width);
        const auto y = static_cast<std::uint32_t>(first_incomplete / width);
        std::string names;
        for (const PartInfo& p : m.parts) names += (names.empty() ? "" : ", ") + p.name;
        throw PartError("merge: missing coverage: " + std::to_string(incomplete) + " of " + std::to_string(pixels) +
                        " pixels lack samples; the first, pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                        "), has no samples " + missing_samples(m.parts, x, y, spp) + " of [0, " +
                        std::to_string(spp) + ") in " + names);
    }

    Image out(static_cast<int>(width), static_cast<int>(height), channels);
    const double inv_spp = 1.0 / spp;
    for (std::size_t p = 0; p < pixels; ++p) {
        const int x = static_cast<int>(p % width), y = static_cast<int>(p / width);
        if (holders[p] == 1) {  // one part holds every sample: its floats are the whole render's
            const RenderPart& part = parts[holder[p]];
            const PixelRegion& r = m.parts[holder[p]].region;
            for (std::size_t c = 0; c < nc; ++c)
                out.at(x, y, static_cast<int>(c)) = part.image.at(x - static_cast<int>(r.x0), y - static_cast<int>(r.y0),
                                                                  part.image.channel_index(channels[c]));
            continue;
        }
        for (std::size_t c = 0; c < nc; ++c) {
            const double v = static_cast<int>(c) != z ? sum[p * nc + c] * inv_spp
                             : z_hits[p] > 0          ? sum[p * nc + c] / z_hits[p]
                                                      : static_cast<double>(INFINITY);
            out.at(x, y, static_cast<int>(c)) = static_cast<float>(v);
        }
    }

    PartInfo& w = m.info;
    w = first;
    w.name = "merged";
    w.region = {0, 0, width, height};
    w.sample_first = 0;
    w.sample_count = spp;
    w.parts = 0;
    w.threads = 0;
    w.load_ms = w.build_ms = w.render_ms = 0;
    w.camera_rays = w.bounce_rays = w.shadow_rays = 0;
    for (const PartInfo& p : m.parts) {
        w.parts += p.parts;
        w.threads = std::max(w.threads, p.threads);
        w.load_ms += p.load_ms;
        w.build_ms += p.build_ms;
        w.render_ms += p.render_ms;
        w.camera_rays += p.camera_rays;
        w.bounce_rays += p.bounce_rays;
        w.shadow_rays += p.shadow_rays;
    }
    m.whole.name = "merged";
    m.whole.image = std::move(out);
    m.whole.window = {0, 0, static_cast<int>(width), static_cast<int>(height)};
    m.whole.metadata = part_metadata(w);
    return m;
}

}  // namespace tripla
