#include "io/regular_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "io/scene_error.h"

namespace tripla {

std::string file_type_name(unsigned mode) {
    switch (mode & S_IFMT) {
        case S_IFREG:
            return "a regular file";
        case S_IFDIR:
            return "a directory";
        case S_IFIFO:
            return "a FIFO";
        case S_IFCHR:
            return "a character device";
        case S_IFBLK:
            return "a block device";
        case S_IFSOCK:
            return "a socket";
        case S_IFLNK:
            return "a symbolic link";
        default:
            return "a special file";
    }
}

bool try_read_regular_file(const std::filesystem::path& path, std::uint64_t max_bytes,
                           std::vector<unsigned char>& bytes, std::string& why) {
    // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer forever.
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) {
        why = std::string("cannot open the file: ") + std::strerror(errno);  // errno first
        return false;
    }
    struct stat st {};
    bool ok = ::fstat(fd, &st) == 0;
    if (!ok) why = std::strerror(errno);
    if (ok && !S_ISREG(st.st_mode)) {
        why = S_ISDIR(st.st_mode) ? "is a directory"
                                  : "is not a regular file (it is " + file_type_name(st.st_mode) + ")";
        ok = false;
    }
    const auto size = static_cast<std::uint64_t>(ok ? st.st_size : 0);
    if (ok && size > max_bytes) {
        why = "is " + std::to_string(size) + " bytes, over the limit of " +
              std::to_string(max_bytes);
        ok = false;
    }
    if (ok) {
        bytes.resize(static_cast<std::size_t>(size));
        std::size_t done = 0;
        while (ok && done < bytes.size()) {
            const ssize_t n = ::read(fd, bytes.data() + done, bytes.size() - done);
            if (n < 0 && errno == EINTR) continue;
            if (n < 0) {
                why = std::string("read failed: ") + std::strerror(errno);
                ok = false;
            } else if (n == 0) {
                why = "shrank while being read";
                ok = false;
            } else {
                done += static_cast<std::size_t>(n);
            }
        }
        unsigned char extra = 0;
        if (ok && ::read(fd, &extra, 1) > 0) {
            why = "grew while being read";
            ok = false;
        }
    }
    ::close(fd);
    if (!ok) bytes.clear();
    return ok;
}

std::vector<unsigned char> read_regular_file(const std::filesystem::path& path,
                                             std::uint64_t max_bytes) {
    std::vector<unsigned char> bytes;
    std::string why;
    if (!try_read_regular_file(path, max_bytes, bytes, why)) fail_file(path, why);
    return bytes;
}

}  // namespace tripla
