// Fuzz target of `tripla merge`'s part reader: any bytes, as a file, must give a RenderPart
// and its PartInfo, or ImageIoError / PartError naming the file, never a crash, an
// out-of-bounds access (ASan), undefined behaviour (UBSan) or an allocation the header
// merely claims (the pixel limit below stands for --max-memory). tests/fuzz/README.md.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "split/render_part.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    // The readers take a path (OpenEXR decodes from its own file stream): one file per
    // process, rewritten per input, on tmpfs when there is one.
    static const std::string path = [] {
        const char* dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
        return std::string(dir) + "/tripla-fuzz-part-" + std::to_string(getpid()) + ".exr";
    }();
    if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
        std::fwrite(data, 1, size, f);
        std::fclose(f);
    }
    try {
        const tripla::RenderPart part = tripla::read_render_part(path, std::uint64_t{256} << 20);
        (void)tripla::part_info(part);
    } catch (const tripla::ImageIoError&) {
    } catch (const tripla::PartError&) {
    }
    return 0;
}
