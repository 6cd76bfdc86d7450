// libtripla_oiio.so: the only code that calls OpenImageIO (image/oiio_module.h says why it is
// a dlopen'ed module). Each function catches everything, since exceptions must not decide
// whether a caller across the module boundary sees an error.
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <mutex>
#include <sstream>

#include "image/oiio_module.h"

namespace {

using tripla::detail::DecodedImage;

// libpng prints "libpng error: <text>" on stderr for every error, also under OpenImageIO's
// handler: OpenImageIO 2.4's PNG reader (png_pvt.h, rderr_handler) records the text and
// returns, and libpng then falls through to png_default_error, which prints before it
// longjmps. No OpenImageIO option or API turns that off, so while a file is decoded, fd 2
// points at an in-memory file: libpng's lines are dropped (OpenImageIO's error, which the
// caller reports, holds the same text) and anything else written there meanwhile is passed
// on to the real stderr afterwards. One decode at a time redirects (the mutex).
class QuietDecoderStderr {
  public:
    QuietDecoderStderr() : lock_(mutex()) {
        std::fflush(stderr);
        saved_ = ::dup(STDERR_FILENO);
        capture_ = ::memfd_create("tripla-decoder-stderr", MFD_CLOEXEC);
        if (saved_ < 0 || capture_ < 0 || ::dup2(capture_, STDERR_FILENO) < 0) {
            if (saved_ >= 0) ::close(saved_);
            if (capture_ >= 0) ::close(capture_);
            saved_ = capture_ = -1;  // not redirected: libpng's text reaches stderr
        }
    }
    QuietDecoderStderr(const QuietDecoderStderr&) = delete;
    QuietDecoderStderr& operator=(const QuietDecoderStderr&) = delete;
    ~QuietDecoderStderr() {
        if (saved_ < 0) return;
        std::fflush(stderr);
        ::dup2(saved_, STDERR_FILENO);
        ::close(saved_);
        std::string text;
        char buf[4096];
        for (off_t at = 0; text.size() < (1u << 20);) {
            const ssize_t n = ::pread(capture_, buf, sizeof buf, at);
            if (n <= 0) break;
            text.append(buf, static_cast<std::size_t>(n));
            at += n;
        }
        ::close(capture_);
        std::istringstream lines(text);
        for (std::string line; std::getline(lines, line);) {
            if (line.rfind("libpng error: ", 0) == 0 || line.rfind("libpng warning: ", 0) == 0) continue;
            line += '\n';
            if (::write(STDERR_FILENO, line.data(), line.size()) < 0) break;
        }
    }

  private:
    static std::mutex& mutex() {
        static std::mutex m;
        return m;
    }
    std::lock_guard<std::mutex> lock_;
    int saved_ = -1;
    int capture_ = -1;
};

// OpenImageIO joins the errors it collected with newlines, often one repeating another
// ("Read error: hit end of file" then "PNG read error: IHDR: Read error: hit end of file"):
// the distinct ones, joined with "; ", make one line.
std::string one_message(const std::string& errors) {
    std::vector<std::string> lines;
    std::istringstream in(errors);
    for (std::string line; std::getline(in, line);)
        if (!line.empty()) lines.push_back(line);
    std::string out;
    for (std::size_t i = 0; i < lines.size(); ++i) {
        bool repeated = false;
        for (std::size_t j = 0; j < lines.size() && !repeated; ++j)
            repeated = j != i && lines[j].find(lines[i]) != std::string::npos && (lines[j] != lines[i] || j < i);
        if (!repeated) out += (out.empty() ? "" : "; ") + lines[i];
    }
    return out;
}

void take_spec(const OIIO::ImageSpec& spec, DecodedImage& out) {
    out.width = spec.width;
    out.height = spec.height;
    out.depth = spec.depth;
    out.channels = spec.channelnames;
    out.metadata.clear();
    for (const OIIO::ParamValue& p : spec.extra_attribs) {
        const std::string name = p.name().string();
        if (p.type() == OIIO::TypeDesc::STRING)
            out.metadata.push_back({name, std::string(p.get_string())});
        else if (p.type() == OIIO::TypeDesc::INT)
            out.metadata.push_back({name, p.get_int()});
        else if (p.type() == OIIO::TypeDesc::FLOAT)
            out.metadata.push_back({name, p.get_float()});
    }
}

std::string read_pixels(OIIO::ImageInput& in, DecodedImage& out) {
    const OIIO::ImageSpec& spec = in.spec();
    out.pixels.assign(static_cast<std::size_t>(spec.width) * static_cast<std::size_t>(spec.height) *
                          static_cast<std::size_t>(spec.depth) *
                          static_cast<std::size_t>(spec.nchannels),
                      0.0f);
    if (!in.read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, out.pixels.data())) {
        const std::string e = in.geterror();
        return one_message(e.empty() ? OIIO::geterror() : e);
    }
    in.close();
    return {};
}

std::string read_file(const char* path, DecodedImage& out) noexcept {
    try {
        const QuietDecoderStderr quiet;
        auto in = OIIO::ImageInput::open(path);
        if (!in) return "cannot open as an image: " + one_message(OIIO::geterror());
        take_spec(in->spec(), out);
        const std::string e = read_pixels(*in, out);
        return e.empty() ? e : "cannot read pixels: " + e;
    } catch (const std::exception& e) {
        return e.what();
    }
}

std::string decode_memory(const unsigned char* bytes, std::size_t size, const char* name,
                          int max_side, DecodedImage& out) noexcept {
    try {
        const QuietDecoderStderr quiet;
        OIIO::Filesystem::IOMemReader reader(bytes, size);
        auto in = OIIO::ImageInput::open(name, nullptr, &reader);
        if (!in) return "cannot decode image: " + one_message(OIIO::geterror());
        take_spec(in->spec(), out);
        const OIIO::ImageSpec& spec = in->spec();
        if (spec.width <= 0 || spec.height <= 0 || spec.depth != 1 || spec.nchannels < 1 ||
            (max_side > 0 && (spec.width > max_side || spec.height > max_side)))
            return "unsupported image size " + std::to_string(spec.width) + "x" +
                   std::to_string(spec.height) + "x" + std::to_string(spec.nchannels) +
                   " channels";
        const std::string e = read_pixels(*in, out);
        return e.empty() ? e : "cannot decode image: " + e;
    } catch (const std::exception& e) {
        return e.what();
    }
}

std::string probe_memory(const unsigned char* bytes, std::size_t size, const char* name,
                         DecodedImage& out) noexcept {
    try {
        const QuietDecoderStderr quiet;
        OIIO::Filesystem::IOMemReader reader(bytes, size);
        auto in = OIIO::ImageInput::open(name, nullptr, &reader);
        if (!in) return "cannot decode image: " + one_message(OIIO::geterror());
        take_spec(in->spec(), out);
        out.channels.resize(static_cast<std::size_t>(std::max(in->spec().nchannels, 0)));
        return {};
    } catch (const std::exception& e) {
        return e.what();
    }
}

std::string encode_uint8(const char* name, int width, int height, int channels,
                         const unsigned char* pixels, std::vector<unsigned char>& bytes) noexcept {
    try {
        auto out = OIIO::ImageOutput::create(name);
        if (!out) return "no writer for this extension: " + OIIO::geterror();
        // Encoded into memory (OpenImageIO's ioproxy), so the caller writes the bytes
        // through its atomic file (image/atomic_file.h).
        OIIO::Filesystem::IOVecOutput memory(bytes);
        OIIO::ImageSpec spec(width, height, channels, OIIO::TypeDesc::UINT8);
        void* proxy = &memory;
        spec.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
        bool ok = out->open(name, spec);
        ok = ok && out->write_image(OIIO::TypeDesc::UINT8, pixels);
        std::string error = ok ? std::string() : out->geterror();
        ok = out->close() && ok;
        if (!ok && error.empty()) error = out->geterror();
        return ok ? std::string() : (error.empty() ? std::string("encoding failed") : error);
    } catch (const std::exception& e) {
        return e.what();
    }
}

bool has_writer(const char* name) noexcept {
    try {
        return OIIO::ImageOutput::create(name) != nullptr;
    } catch (const std::exception&) {
        return false;
    }
}

constexpr tripla::detail::OiioCodecs kCodecs = {tripla::detail::kOiioCodecsAbi, read_file,
                                                probe_memory, decode_memory, encode_uint8,
                                                has_writer};

}  // namespace

extern "C" __attribute__((visibility("default"))) const tripla::detail::OiioCodecs*
tripla_oiio_codecs() {
    return &kCodecs;
}
