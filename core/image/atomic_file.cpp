#include "image/atomic_file.h"

#include <fcntl.h>
#include <limits.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <system_error>

#include "image/exr_io.h"
#include "io/scene_error.h"

namespace tripla {

namespace fs = std::filesystem;

namespace {

// errno as text, read at once: any later call (even a successful one) may change errno,
// and a message read later can say "cannot rename ...: Success".
std::string errno_text(int error) { return std::strerror(error); }

fs::path directory_of(const fs::path& path) {
    return path.parent_path().empty() ? fs::path(".") : path.parent_path();
}

void fsync_directory(const fs::path& path) {
    const int fd = ::open(directory_of(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;  // best effort: durability of the name, not correctness
    ::fsync(fd);
    ::close(fd);
}

// The named temporaries in flight, for remove_temporaries_on_signal. Fixed storage, so the
// handler touches nothing but these bytes and unlink(2). 64 slots: a run has at most three
// outputs (image, preview, report); more concurrent writers fall back to no registration.
constexpr int kSlots = 64;
char g_names[kSlots][PATH_MAX];
std::atomic<int> g_state[kSlots];  // 0 free, 1 being filled, 2 registered

void register_temporary(const std::string& name) noexcept {
    if (name.size() >= PATH_MAX) return;
    for (int i = 0; i < kSlots; ++i) {
        int expected = 0;
        if (g_state[i].compare_exchange_strong(expected, 1)) {
            std::memcpy(g_names[i], name.c_str(), name.size() + 1);
            g_state[i].store(2);
            return;
        }
    }
}

void unregister_temporary(const std::string& name) noexcept {
    for (int i = 0; i < kSlots; ++i)
        if (g_state[i].load() == 2 && name == g_names[i]) {
            g_state[i].store(0);
            return;
        }
}

void remove_named(const std::string& name) noexcept {
    ::unlink(name.c_str());
    unregister_temporary(name);
}

// Gives the open file `fd` the name `name` (which must not exist).
int link_descriptor(int fd, const fs::path& name) {
    // AT_EMPTY_PATH needs CAP_DAC_READ_SEARCH; the /proc/self/fd link works for anyone.
    if (::linkat(fd, "", AT_FDCWD, name.c_str(), AT_EMPTY_PATH) == 0) return 0;
    if (errno == EEXIST) return EEXIST;
    const std::string proc = "/proc/self/fd/" + std::to_string(fd);
    if (::linkat(AT_FDCWD, proc.c_str(), AT_FDCWD, name.c_str(), AT_SYMLINK_FOLLOW) == 0) return 0;
    return errno;
}

}  // namespace

void check_replaceable(const fs::path& path, bool overwrite) {
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0) return;  // absent (or unreachable: the open says why)
    if (S_ISDIR(st.st_mode)) fail_file<ImageIoError>(path, "is a directory");
    if (!S_ISREG(st.st_mode))
        fail_file<ImageIoError>(path, "exists and is not a regular file (" +
                                          std::string(S_ISLNK(st.st_mode) ? "a symbolic link" : "a special file") +
                                          "); never replaced, also not with --force");
    if (!overwrite) fail_file<ImageIoError>(path, "exists; not overwritten");
}

fs::path atomic_temp_path(const fs::path& path) {
    static std::atomic<unsigned> counter{0};
    const std::string name = "." + path.stem().string() + ".tmp-" + std::to_string(getpid()) +
                             "-" + std::to_string(counter++) + path.extension().string();
    const fs::path tmp = path.parent_path() / name;
    register_temporary(tmp.string());
    return tmp;
}

void discard_temporary(const fs::path& tmp) noexcept { remove_named(tmp.string()); }

// Rename when overwriting, otherwise link + unlink, which fails with EEXIST instead of
// replacing a file that appeared meanwhile.
void commit_atomically(const fs::path& tmp, const fs::path& path, bool overwrite) {
    const int fd = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd >= 0) {
        const bool synced = ::fsync(fd) == 0;
        const int error = errno;
        ::close(fd);
        if (!synced) {
            discard_temporary(tmp);
            fail_file<ImageIoError>(path, "cannot flush the file to disk: " + errno_text(error));
        }
    }
    try {
        check_replaceable(path, overwrite);
    } catch (...) {
        discard_temporary(tmp);
        throw;
    }
    if (overwrite) {
        if (::rename(tmp.c_str(), path.c_str()) != 0) {
            const int error = errno;
            discard_temporary(tmp);
            fail_file<ImageIoError>(path, "cannot rename the temporary file into place: " + errno_text(error));
        }
        unregister_temporary(tmp.string());
    } else {
        if (::link(tmp.c_str(), path.c_str()) != 0) {
            const int error = errno;
            discard_temporary(tmp);
            fail_file<ImageIoError>(path, error == EEXIST ? std::string("exists; not overwritten")
                                                          : "cannot create: " + errno_text(error));
        }
        discard_temporary(tmp);
    }
    fsync_directory(path);
}

PendingFile::PendingFile(fs::path destination, bool overwrite)
    : destination_(std::move(destination)), overwrite_(overwrite) {
    check_replaceable(destination_, overwrite_);
    const fs::path dir = directory_of(destination_);
    fd_ = ::open(dir.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666);
    if (fd_ < 0 && (errno == EOPNOTSUPP || errno == EISDIR || errno == EINVAL)) {
        // No O_TMPFILE on this file system: a named temporary, removed on failure or signal.
        named_temp_ = atomic_temp_path(destination_).string();
        fd_ = ::open(named_temp_.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0666);
        if (fd_ < 0) {
            const int error = errno;
            remove_named(named_temp_);
            named_temp_.clear();
            fail_file<ImageIoError>(destination_,
                                    "cannot create a file in " + dir.string() + ": " + errno_text(error));
        }
    } else if (fd_ < 0) {
        const int error = errno;
        fail_file<ImageIoError>(destination_, (error == ENOENT ? "the directory " + dir.string() + " does not exist"
                                                               : "cannot create a file in " + dir.string() + ": " +
                                                                     errno_text(error)));
    }
}

PendingFile::PendingFile(PendingFile&& o) noexcept
    : destination_(std::move(o.destination_)), overwrite_(o.overwrite_), fd_(o.fd_),
      named_temp_(std::move(o.named_temp_)), committed_(o.committed_), created_(o.created_) {
    o.fd_ = -1;
    o.named_temp_.clear();
}

PendingFile::~PendingFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!named_temp_.empty() && !committed_) remove_named(named_temp_);
}

void PendingFile::write(std::span<const unsigned char> bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            const int error = n < 0 ? errno : EIO;
            fail_file<ImageIoError>(destination_, "write failed after " + std::to_string(done) + " of " +
                                                      std::to_string(bytes.size()) + " bytes: " + errno_text(error));
        }
        done += static_cast<std::size_t>(n);
    }
}

void PendingFile::commit() {
    if (::fsync(fd_) != 0) {
        const int error = errno;
        fail_file<ImageIoError>(destination_, "cannot flush the file to disk: " + errno_text(error));
    }
    check_replaceable(destination_, overwrite_);
    struct stat before {};
    const bool existed = ::lstat(destination_.c_str(), &before) == 0;
    if (!named_temp_.empty()) {
        ::close(fd_);
        fd_ = -1;
        const fs::path tmp = named_temp_;
        named_temp_.clear();
        commit_atomically(tmp, destination_, overwrite_);
    } else if (!overwrite_) {
        const int error = link_descriptor(fd_, destination_);
        if (error != 0)
            fail_file<ImageIoError>(destination_, error == EEXIST ? std::string("exists; not overwritten")
                                                                  : "cannot create: " + errno_text(error));
        fsync_directory(destination_);
    } else {
        const fs::path tmp = atomic_temp_path(destination_);
        const int error = link_descriptor(fd_, tmp);
        if (error != 0) {
            remove_named(tmp.string());
            fail_file<ImageIoError>(destination_, "cannot create a temporary name in " +
                                                      directory_of(destination_).string() + ": " + errno_text(error));
        }
        if (::rename(tmp.c_str(), destination_.c_str()) != 0) {
            const int rename_error = errno;
            remove_named(tmp.string());
            fail_file<ImageIoError>(destination_, "cannot rename the temporary file into place: " +
                                                      errno_text(rename_error));
        }
        unregister_temporary(tmp.string());
        fsync_directory(destination_);
    }
    committed_ = true;
    created_ = !existed;
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
}

void PendingFile::uncommit() noexcept {
    if (committed_ && created_) ::unlink(destination_.c_str());
    committed_ = false;
}

void commit_together(std::span<PendingFile> files) {
    for (std::size_t i = 0; i < files.size(); ++i) {
        try {
            files[i].commit();
        } catch (...) {
            for (std::size_t j = 0; j < i; ++j) files[j].uncommit();
            throw;
        }
    }
}

void write_file_atomically(const fs::path& path, std::span<const unsigned char> bytes,
                           bool overwrite) {
    PendingFile file(path, overwrite);
    file.write(bytes);
    file.commit();
}

void write_text_atomically(const fs::path& path, const std::string& text, bool overwrite) {
    write_file_atomically(
        path, {reinterpret_cast<const unsigned char*>(text.data()), text.size()}, overwrite);
}

void remove_temporaries_on_signal() noexcept {
    for (int i = 0; i < kSlots; ++i)
        if (g_state[i].load() == 2) ::unlink(g_names[i]);
}

}  // namespace tripla
