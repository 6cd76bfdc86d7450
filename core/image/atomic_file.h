#pragma once
/// Atomic file output. A file is written as an unnamed inode (open(2) with O_TMPFILE in the
/// destination's directory), flushed, and only then given its name with linkat(2): until
/// that moment nothing exists under any name, so a crash, SIGKILL or a full disk leaves
/// nothing behind, and a reader never sees a partial file. Without `overwrite` the name is
/// given by linkat itself, which fails if the name exists (also when another process made
/// it meanwhile, e.g. two Slurm tasks rendering the same part). With `overwrite` the inode
/// is linked under a temporary name and renamed over the destination, which must be a
/// regular file (never a device, FIFO, directory or symlink); only that last step has a
/// named temporary, and the signal handler of app/ removes it
/// (remove_temporaries_on_signal). File systems without O_TMPFILE get a named temporary
/// from the start, removed the same way.
///
/// Several outputs of one run are written first, then committed together
/// (commit_together), so an error in any write commits none. Every error throws
/// ImageIoError naming the destination and the system's reason. Thread safe for distinct
/// destinations.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace tripla {

/// One output file being written.
class PendingFile {
  public:
    /// Opens the unnamed file in `destination`'s directory. Throws ImageIoError when the
    /// directory is missing or not writable, or (checked now and again at commit) the
    /// destination exists and `overwrite` is off or it is not a regular file.
    PendingFile(std::filesystem::path destination, bool overwrite);
    PendingFile(PendingFile&& other) noexcept;
    PendingFile& operator=(PendingFile&&) = delete;
    PendingFile(const PendingFile&) = delete;
    PendingFile& operator=(const PendingFile&) = delete;
    /// Closes the file; unless committed, nothing of it remains.
    ~PendingFile();

    const std::filesystem::path& destination() const noexcept { return destination_; }
    /// Appends bytes; throws ImageIoError on any failed or short write (ENOSPC, EFBIG under
    /// `ulimit -f` with SIGXFSZ ignored, EIO).
    void write(std::span<const unsigned char> bytes);
    /// fsync, then gives the file its name (see the header comment). Throws ImageIoError.
    void commit();
    /// Undoes a commit made without overwrite (removes the name it created); for
    /// commit_together when a later file fails. No effect otherwise.
    void uncommit() noexcept;

  private:
    std::filesystem::path destination_;
    bool overwrite_;
    int fd_ = -1;
    std::string named_temp_;  // the fallback without O_TMPFILE; empty otherwise
    bool committed_ = false;
    bool created_ = false;  // the commit made a new name (no file was replaced)
};

/// Commits `files` in order. If one fails, the files this call created are removed again
/// (replaced files cannot be restored: with --force the earlier ones stay replaced), and
/// the error is rethrown.
void commit_together(std::span<PendingFile> files);

/// Writes `bytes` to `path` atomically.
void write_file_atomically(const std::filesystem::path& path, std::span<const unsigned char> bytes,
                           bool overwrite);

/// Writes `text` to `path` atomically.
void write_text_atomically(const std::filesystem::path& path, const std::string& text,
                           bool overwrite);

/// Throws ImageIoError naming `path` when it exists and is not a regular file (checked
/// without following a symlink), or exists and `overwrite` is off.
void check_replaceable(const std::filesystem::path& path, bool overwrite);

/// For a writer that can only write to a file name (a library without a memory or stream
/// interface): a temporary name next to `path` with the same extension, registered for
/// remove_temporaries_on_signal until commit_atomically or discard_temporary.
std::filesystem::path atomic_temp_path(const std::filesystem::path& path);
/// Moves the finished temporary `tmp` to `path` (fsync first). Removes `tmp` on failure.
void commit_atomically(const std::filesystem::path& tmp, const std::filesystem::path& path,
                       bool overwrite);
/// Removes a temporary from atomic_temp_path that will not be committed.
void discard_temporary(const std::filesystem::path& tmp) noexcept;

/// Unlinks every named temporary currently in flight. Async-signal-safe (only unlink(2) on
/// preformatted names): for SIGINT/SIGTERM handlers.
void remove_temporaries_on_signal() noexcept;

}  // namespace tripla
