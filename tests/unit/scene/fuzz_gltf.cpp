// Fuzz target of the glTF loader: any bytes must give a Scene or a SceneError, never a crash,
// an out-of-bounds read (ASan) or undefined behaviour (UBSan).
//
// With clang (libFuzzer): the build and the commands are in tests/fuzz/README.md
// (target tripla_fuzz_gltf, defined in tests/fuzz/CMakeLists.txt).
// Without clang (GCC has no libFuzzer), the same entry point is built with a small driver
// (TRIPLA_FUZZ_DRIVER) that replays the files given and then mutates them deterministically:
//   build/dev/tests/unit/scene/tripla_fuzz_gltf_replay [-n ITERATIONS] FILE...
#include <cstddef>
#include <cstdint>
#include <span>

#include "scene/gltf_load.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        tripla::LoadOptions options;
        // Hostile counts must fail fast rather than allocate up to the 2 GiB default.
        options.max_accessor_bytes = std::size_t{64} << 20;
        // The base directory does not exist, so external URIs resolve to nothing.
        tripla::load_gltf_from_memory(std::span<const unsigned char>(data, size), "fuzz.gltf",
                                      "/nonexistent-fuzz-dir", options);
    } catch (const tripla::SceneError&) {
    }
    return 0;
}

#if defined(TRIPLA_FUZZ_DRIVER)
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

// Bytes that end strings, numbers and lengths in JSON and GLB headers.
constexpr std::uint8_t kInteresting[] = {0, 0xFF, 0x7F, 0x80, '-', '9', '"', ','};

int main(int argc, char** argv) {
    long iterations = 20000;
    std::vector<std::vector<std::uint8_t>> seeds;
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "-n") == 0 && i + 1 < argc) {
            iterations = std::strtol(argv[++i], nullptr, 10);
            continue;
        }
        std::ifstream in(argv[i], std::ios::binary);
        seeds.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
        LLVMFuzzerTestOneInput(seeds.back().data(), seeds.back().size());
    }
    if (seeds.empty()) return 0;
    // xorshift64 with a fixed seed: a failing iteration is reproducible from its number.
    std::uint64_t state = 0x9E3779B97F4A7C15ull;
    const auto next = [&state] {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        return state;
    };
    for (long it = 0; it < iterations; ++it) {
        std::vector<std::uint8_t> b = seeds[next() % seeds.size()];
        const int edits = 1 + static_cast<int>(next() % 8);
        for (int e = 0; e < edits && !b.empty(); ++e) {
            const std::size_t at = next() % b.size();
            switch (next() % 5) {
                case 0:  // flip a bit
                    b[at] ^= static_cast<std::uint8_t>(1u << (next() % 8));
                    break;
                case 1:  // a digit: changes numbers in JSON text
                    b[at] = static_cast<std::uint8_t>('0' + next() % 10);
                    break;
                case 2:  // an interesting byte
                    b[at] = kInteresting[next() % sizeof kInteresting];
                    break;
                case 3:  // truncate
                    b.resize(at);
                    break;
                default:  // duplicate a slice
                    b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), b.begin(),
                             b.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(at, 64)));
                    break;
            }
        }
        LLVMFuzzerTestOneInput(b.data(), b.size());
    }
    std::printf("tripla_fuzz_gltf_replay: %ld mutated inputs, no crash\n", iterations);
    return 0;
}
#endif
