#pragma once
// The tools' command-line parsing, by the project's rule for a bad command line (the rule
// app/cli.cpp follows for tripla): --help (and --help-all, --version) prints and exits 0;
// any other parse error, an unknown option, a value that does not convert or fails its
// check, a missing required option, is one line on stderr,
//   <tool>: <CLI11's reason, which names the option> (see <tool> --help)
// and exit code 2. CLI11_PARSE and App::exit return CLI11's own codes instead (105 for a bad
// value, 109 for an unknown option) and add a second line. tests/app/tools_cli_test.sh.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <optional>

namespace tripla::tools {

/// Parses argv into `app`'s options. Returns nothing when the tool should go on, else the
/// exit code to return from main at once.
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv, const char* tool) {
    try {
        app.parse(argc, argv);
    } catch (const CLI::Success& e) {  // --help, --help-all, --version
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "%s: %s (see %s --help)\n", tool, e.what(), tool);
        return 2;
    }
    return std::nullopt;
}

}  // namespace tripla::tools
