// Fuzz target of every EXR reader of tripla under a --max-memory budget: any bytes, as a
// file, go through what `tripla merge` does to a part (the header pre-pass read_exr_header
// with the budget's room, then read_render_part and part_info) and what `--env` does
// (load_environment_map). Each must give its result or an error naming the file, never a
// crash, an out-of-bounds access (ASan), undefined behaviour (UBSan) or memory beyond the
// budget plus the allowance: the ctest entry and the rounds run it with -rss_limit_mb =
// (kFuzzBudget + the sanitized allowance) / MiB, so libFuzzer fails any input that takes
// more (tests/fuzz/README.md, tests/fuzz/CMakeLists.txt).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "image/exr_regions.h"
#include "io/memory_budget.h"
#include "io/scene_error.h"
#include "scene/environment_map.h"
#include "split/render_part.h"

namespace {

// The --max-memory of the fuzzed runs. TRIPLA_FUZZ_BUDGET_MB (tests/fuzz/CMakeLists.txt)
// also sets -rss_limit_mb from it.
constexpr std::uint64_t kFuzzBudget = std::uint64_t{TRIPLA_FUZZ_BUDGET_MB} << 20;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    // The readers take a path (OpenEXR decodes from its own file stream): one file per
    // process, rewritten per input, on tmpfs when there is one.
    static const std::string path = [] {
        const char* dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
        return std::string(dir) + "/tripla-fuzz-exr-" + std::to_string(getpid()) + ".exr";
    }();
    if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
        std::fwrite(data, 1, size, f);
        std::fclose(f);
    }
    // merge (app/merge_command.cpp): the header against the budget, then the part.
    try {
        tripla::MemoryBudget budget(kFuzzBudget);
        const tripla::ExrHeader h = tripla::read_exr_header(path, budget.limit() - budget.used());
        (void)h;
        const tripla::RenderPart part = tripla::read_render_part(path, budget.limit());
        (void)tripla::part_info(part);
    } catch (const tripla::ImageIoError&) {
    } catch (const tripla::PartError&) {
    } catch (const tripla::SceneError&) {
    }
    // --env (app/env_option.cpp): the environment map against its own budget.
    try {
        tripla::MemoryBudget budget(kFuzzBudget);
        (void)tripla::load_environment_map(path, budget);
    } catch (const tripla::SceneError&) {
    }
    return 0;
}
