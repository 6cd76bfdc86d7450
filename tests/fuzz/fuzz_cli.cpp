// Fuzz target of the command-line parser: the input is split at NUL bytes into argv, and
// parse_cli must return options or an exit code, never crash or read out of bounds.
// CLI11 prints help and errors: run with -close_fd_mask=3 (libFuzzer keeps its own copy of
// stderr for its reports). tests/fuzz/README.md.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "cli.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::vector<std::string> args{"tripla"};
    std::string current;
    for (std::size_t i = 0; i < size; ++i) {
        if (data[i] == 0) {
            args.push_back(current);
            current.clear();
        } else {
            current.push_back(static_cast<char>(data[i]));
        }
    }
    if (!current.empty()) args.push_back(current);
    if (args.size() > 64) return 0;  // the parser's cost is per argument; 64 is plenty
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    int exit_code = 0;
    (void)tripla::app::parse_cli(static_cast<int>(args.size()), argv.data(), exit_code);
    return 0;
}
