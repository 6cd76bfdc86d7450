#include "image/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <fstream>
#include <system_error>

#include "image/exr_io.h"

namespace tripla {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const fs::path& path, const std::string& what) {
    throw ImageIoError(path.string() + ": " + what);
}

void fsync_path(const fs::path& p, int flags) {
    const int fd = ::open(p.c_str(), flags);
    if (fd < 0) return;  // best effort: durability, not correctness, depends on it
    ::fsync(fd);
    ::close(fd);
}

}  // namespace

fs::path atomic_temp_path(const fs::path& path) {
    static std::atomic<unsigned> counter{0};
    const std::string name = "." + path.stem().string() + ".tmp-" + std::to_string(getpid()) +
                             "-" + std::to_string(counter++) + path.extension().string();
    return path.parent_path() / name;
}

// Rename when overwriting, otherwise link + unlink, which fails with EEXIST instead of
// replacing a file that appeared meanwhile. File systems without hard links fall back to
// check-then-rename.
void commit_atomically(const fs::path& tmp, const fs::path& path, bool overwrite) {
    fsync_path(tmp, O_RDONLY);
    std::error_code ec;
    if (overwrite) {
        fs::rename(tmp, path, ec);
        if (ec) {
            fs::remove(tmp, ec);
            fail(path, "cannot rename the temporary file into place: " + ec.message());
        }
    } else if (::link(tmp.c_str(), path.c_str()) == 0) {
        fs::remove(tmp, ec);
    } else if (errno == EEXIST) {
        fs::remove(tmp, ec);
        fail(path, "exists; not overwritten");
    } else {
        if (fs::exists(path)) {
            fs::remove(tmp, ec);
            fail(path, "exists; not overwritten");
        }
        fs::rename(tmp, path, ec);
        if (ec) {
            fs::remove(tmp, ec);
            fail(path, "cannot rename the temporary file into place: " + ec.message());
        }
    }
    const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
    fsync_path(dir, O_RDONLY | O_DIRECTORY);
}

void write_text_atomically(const fs::path& path, const std::string& text, bool overwrite) {
    const fs::path tmp = atomic_temp_path(path);
    {
        std::ofstream out(tmp, std::ios::binary);
        out << text;
        out.flush();
        if (!out) {
            std::error_code ec;
            fs::remove(tmp, ec);
            fail(path, "cannot write");
        }
    }
    commit_atomically(tmp, path, overwrite);
}

}  // namespace tripla
