#include "image/exr_openexr.h"

#include <ImfChannelList.h>
#include <ImfCompressionAttribute.h>
#include <ImfFloatAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <ImathBox.h>
#include <half.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "image/exr_header_scan.h"

namespace tripla::detail {
namespace {

namespace fs = std::filesystem;

/// OpenImageIO's names for the compression methods, which earlier tripla files were read
/// with ("compression" = "zip"), so metadata readers see the same strings.
const char* compression_name(Imf::Compression c) noexcept {
    switch (c) {
        case Imf::NO_COMPRESSION: return "none";
        case Imf::RLE_COMPRESSION: return "rle";
        case Imf::ZIPS_COMPRESSION: return "zips";
        case Imf::ZIP_COMPRESSION: return "zip";
        case Imf::PIZ_COMPRESSION: return "piz";
        case Imf::PXR24_COMPRESSION: return "pxr24";
        case Imf::B44_COMPRESSION: return "b44";
        case Imf::B44A_COMPRESSION: return "b44a";
        case Imf::DWAA_COMPRESSION: return "dwaa";
        case Imf::DWAB_COMPRESSION: return "dwab";
        default: return "unknown";
    }
}

/// Sort key of a channel name: layer (text before the last '.'), then R, G, B, A, then the
/// rest by name. An empty layer sorts first.
struct ChannelKey {
    std::string layer;
    int rank;
    std::string suffix;
    friend auto operator<=>(const ChannelKey&, const ChannelKey&) = default;
};

ChannelKey channel_key(const std::string& name) {
    const std::size_t dot = name.rfind('.');
    ChannelKey k;
    k.layer = dot == std::string::npos ? std::string() : name.substr(0, dot);
    k.suffix = dot == std::string::npos ? name : name.substr(dot + 1);
    constexpr std::array<const char*, 4> first = {"R", "G", "B", "A"};
    k.rank = static_cast<int>(first.size());
    for (std::size_t i = 0; i < first.size(); ++i)
        if (k.suffix == first[i]) k.rank = static_cast<int>(i);
    return k;
}

/// An OpenEXR output stream into memory, so the file's bytes go through the caller's
/// atomic file (image/atomic_file.h) and nothing is written under any name before commit.
class MemoryOStream : public Imf::OStream {
public:
    explicit MemoryOStream(std::vector<unsigned char>& bytes) : Imf::OStream("memory"), bytes_(bytes) {}
    void write(const char c[], int n) override {
        const std::size_t end = position_ + static_cast<std::size_t>(n);
        if (end > bytes_.size()) bytes_.resize(end);
        std::copy(c, c + n, reinterpret_cast<char*>(bytes_.data()) + position_);
        position_ = end;
    }
    std::uint64_t tellp() override { return position_; }
    void seekp(std::uint64_t pos) override { position_ = static_cast<std::size_t>(pos); }

private:
    std::vector<unsigned char>& bytes_;
    std::size_t position_ = 0;
};

}  // namespace

bool has_exr_magic(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    unsigned char magic[4] = {0, 0, 0, 0};
    in.read(reinterpret_cast<char*>(magic), 4);
    return in.gcount() == 4 && magic[0] == 0x76 && magic[1] == 0x2f && magic[2] == 0x31 &&
           magic[3] == 0x01;
}

std::vector<unsigned char> encode_openexr(const Image& image, std::span<const ImageAttribute> metadata,
                                          ExrPixelType pixel_type, const ExrPlacement& placement) {
    const Imath::Box2i display(Imath::V2i(0, 0),
                               Imath::V2i(placement.full_width - 1, placement.full_height - 1));
    const Imath::Box2i data(Imath::V2i(placement.x, placement.y),
                            Imath::V2i(placement.x + image.width - 1,
                                       placement.y + image.height - 1));
    Imf::Header header(display, data, 1.0f, Imath::V2f(0.0f, 0.0f), 1.0f, Imf::INCREASING_Y,
                       Imf::ZIP_COMPRESSION);
    for (const ImageAttribute& a : metadata) {
        if (const auto* s = std::get_if<std::string>(&a.value))
            header.insert(a.name, Imf::StringAttribute(*s));
        else if (const auto* i = std::get_if<int>(&a.value))
            header.insert(a.name, Imf::IntAttribute(*i));
        else
            header.insert(a.name, Imf::FloatAttribute(std::get<float>(a.value)));
    }
    const bool half = pixel_type == ExrPixelType::half;
    const Imf::PixelType type = half ? Imf::HALF : Imf::FLOAT;
    const std::size_t nc = image.channels.size();
    // Half pixels need their own buffer; float ones are written from the image in place.
    std::vector<Imath::half> halves;
    if (half) {
        halves.resize(image.pixels.size());
        for (std::size_t i = 0; i < halves.size(); ++i) halves[i] = Imath::half(image.pixels[i]);
    }
    const std::size_t element = half ? sizeof(Imath::half) : sizeof(float);
    const std::size_t x_stride = nc * element;
    const std::size_t y_stride = x_stride * static_cast<std::size_t>(image.width);
    const char* base = half ? reinterpret_cast<const char*>(halves.data())
                            : reinterpret_cast<const char*>(image.pixels.data());
    Imf::FrameBuffer frame;
    for (std::size_t c = 0; c < nc; ++c) {
        header.channels().insert(image.channels[c], Imf::Channel(type));
        frame.insert(image.channels[c],
                     Imf::Slice::Make(type, base + c * element, data, x_stride, y_stride));
    }
    std::vector<unsigned char> bytes;
    MemoryOStream stream(bytes);
    {
        Imf::OutputFile out(stream, header);
        out.setFrameBuffer(frame);
        out.writePixels(image.height);
    }  // the destructor writes the line offset table
    return bytes;
}

OpenExrHeader read_openexr_header(const fs::path& path, std::uint64_t max_header_bytes) {
    // Before OpenEXR allocates what the header claims.
    if (const auto overclaim = exr_header_overclaim(path, max_header_bytes)) throw std::runtime_error(*overclaim);
    Imf::InputFile in(path.c_str());
    const Imf::Header& header = in.header();
    const Imath::Box2i data = header.dataWindow();
    const Imath::Box2i display = header.displayWindow();
    OpenExrHeader h;
    h.width = static_cast<long long>(data.max.x) - data.min.x + 1;
    h.height = static_cast<long long>(data.max.y) - data.min.y + 1;
    for (auto it = header.channels().begin(); it != header.channels().end(); ++it) ++h.channels;
    h.placement = {data.min.x, data.min.y, display.max.x - display.min.x + 1,
                   display.max.y - display.min.y + 1};
    h.display_x = display.min.x;
    h.display_y = display.min.y;
    return h;
}

OpenExrFile read_openexr(const fs::path& path) {
    Imf::InputFile in(path.c_str());
    const Imf::Header& header = in.header();
    const Imath::Box2i data = header.dataWindow();
    const Imath::Box2i display = header.displayWindow();
    std::vector<std::string> names;
    for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
        if (it.channel().xSampling != 1 || it.channel().ySampling != 1)
            throw std::runtime_error(std::string("channel ") + it.name() + " is subsampled");
        names.emplace_back(it.name());
    }
    std::stable_sort(names.begin(), names.end(), [](const std::string& a, const std::string& b) {
        return channel_key(a) < channel_key(b);
    });
    const long long width = static_cast<long long>(data.max.x) - data.min.x + 1;
    const long long height = static_cast<long long>(data.max.y) - data.min.y + 1;
    // 2^15 per side bounds what a hostile header can make us allocate before any pixel is
    // read; tripla's own images are far smaller.
    constexpr long long kMaxSide = 1 << 15;
    if (width <= 0 || height <= 0 || width > kMaxSide || height > kMaxSide || names.empty())
        throw std::runtime_error("unsupported image size " + std::to_string(width) + " x " +
                                 std::to_string(height) + " with " +
                                 std::to_string(names.size()) + " channels");
    OpenExrFile f;
    f.file.image = Image(static_cast<int>(width), static_cast<int>(height), names);
    f.placement = {data.min.x, data.min.y, display.max.x - display.min.x + 1,
                   display.max.y - display.min.y + 1};
    f.display_x = display.min.x;
    f.display_y = display.min.y;
    const std::size_t x_stride = names.size() * sizeof(float);
    const std::size_t y_stride = x_stride * static_cast<std::size_t>(width);
    char* base = reinterpret_cast<char*>(f.file.image.pixels.data());
    Imf::FrameBuffer frame;
    for (std::size_t c = 0; c < names.size(); ++c)
        frame.insert(names[c], Imf::Slice::Make(Imf::FLOAT, base + c * sizeof(float), data,
                                                x_stride, y_stride));
    in.setFrameBuffer(frame);
    in.readPixels(data.min.y, data.max.y);
    for (auto it = header.begin(); it != header.end(); ++it) {
        const Imf::Attribute& a = it.attribute();
        if (const auto* s = dynamic_cast<const Imf::StringAttribute*>(&a))
            f.file.metadata.push_back({it.name(), s->value()});
        else if (const auto* i = dynamic_cast<const Imf::IntAttribute*>(&a))
            f.file.metadata.push_back({it.name(), i->value()});
        else if (const auto* v = dynamic_cast<const Imf::FloatAttribute*>(&a))
            f.file.metadata.push_back({it.name(), v->value()});
        else if (const auto* c = dynamic_cast<const Imf::CompressionAttribute*>(&a))
            f.file.metadata.push_back({it.name(), std::string(compression_name(c->value()))});
    }
    return f;
}

}  // namespace tripla::detail
