#pragma once
/// Atomic file output. A file is written as an unnamed inode (open(2) with O_TMPFILE in the
/// destination's directory), flushed, and only then given a name with linkat(2), so a
/// reader never sees a partial file. File systems without O_TMPFILE (NFS) get a hidden named
/// temporary from the start. Without `overwrite` a destination is never replaced, also not a
/// file that appears meanwhile; with `overwrite` only a regular file is replaced (never a
/// device, FIFO, directory or symlink).
///
/// Every name tripla gives beside an output is hidden and says whose it is:
///     .NAME.tripla-HOST-PID-START-N.KIND
/// NAME the output's file name, HOST this machine's name (letters, digits and _), PID and
/// START the process id and its start time (/proc/PID/stat), N a counter, and KIND `new` (a
/// new output, or a temporary being written), `old` (a hard link to the output it replaces,
/// kept until the new set is in place) or `commit` (the journal of a commit of several
/// files). The signal handler of app/ removes the `new` and `old` names of the files being
/// written (remove_temporaries_on_signal); after kill -9 the next run on the same outputs
/// finishes or removes them (recover_interrupted_outputs).
///
/// Several outputs of one run are committed together (commit_together): all are written,
/// flushed and named `new`, each replaced output gets an `old` link, a journal listing them
/// is written beside every output, and only then are the outputs renamed into place
/// one by one. If one of those steps fails, the outputs already replaced are put back from
/// their `old` links and the error is rethrown: the old set stays (on a file system without
/// hard links, the files without an `old` link are renamed last, and one replaced before the
/// failure stays replaced; the message names it). After kill -9 at any
/// moment the visible outputs are the old set, the new set, or a mix with the journal beside
/// it, which the next run finishes (every new file still there) or undoes (otherwise).
/// Every error throws ImageIoError naming the destination and the system's reason. Thread
/// safe for distinct destinations.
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

  private:
    friend void commit_together(std::span<PendingFile> files);
    /// fsync, then gives the file its hidden `new` name (a no-op for a named temporary).
    void stage();

    std::filesystem::path destination_;
    bool overwrite_;
    int fd_ = -1;
    std::string hidden_;  // the hidden `new` name: from the start without O_TMPFILE, else once staged
    bool committed_ = false;
};

/// Commits `files` together (see the header comment): either every one is in place, or the
/// old files are back and ImageIoError is thrown. If even putting an old file back fails,
/// the message says so and the journal stays for the next run to finish the undoing.
void commit_together(std::span<PendingFile> files);

/// Finishes or removes what a killed tripla left beside `paths` (each an output or input of
/// this run): for each journal of a dead run, the commit is finished when every new file is
/// still there and undone otherwise; then the dead runs' other `new` and `old` names are
/// removed. Only names of the pattern above for these paths' file names, left by a process
/// of this host that no longer runs, are touched. Returns one line per thing done or left
/// alone (a leftover of another host, whose process cannot be checked from here).
std::vector<std::string> recover_interrupted_outputs(const std::vector<std::filesystem::path>& paths);

/// Empty when the hidden names tripla derives from `destination` fit the file system's
/// limits (NAME_MAX of its directory, PATH_MAX also for the absolute form); else the reason,
/// with the longest name that would fit.
std::string output_name_problem(const std::filesystem::path& destination);

/// Writes `bytes` to `path` atomically.
void write_file_atomically(const std::filesystem::path& path, std::span<const unsigned char> bytes,
                           bool overwrite);

/// Writes `text` to `path` atomically.
void write_text_atomically(const std::filesystem::path& path, const std::string& text,
                           bool overwrite);

/// Throws ImageIoError naming `path` when it exists and is not a regular file (checked
/// without following a symlink), or exists and `overwrite` is off.
void check_replaceable(const std::filesystem::path& path, bool overwrite);

/// A hidden `new` name next to `path` (the pattern above), registered for
/// remove_temporaries_on_signal until discard_temporary.
std::filesystem::path atomic_temp_path(const std::filesystem::path& path);
/// Removes a temporary from atomic_temp_path.
void discard_temporary(const std::filesystem::path& tmp) noexcept;

/// Unlinks every named temporary currently in flight. Async-signal-safe (only unlink(2) on
/// preformatted names): for SIGINT/SIGTERM handlers.
void remove_temporaries_on_signal() noexcept;

}  // namespace tripla
