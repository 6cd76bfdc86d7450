#include "image/atomic_file.h"

#include <dirent.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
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

void fsync_directory_itself(const fs::path& dir) {
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;  // best effort: durability of the name, not correctness
    ::fsync(fd);
    ::close(fd);
}

void fsync_directory(const fs::path& path) { fsync_directory_itself(directory_of(path)); }

// The named temporaries in flight, for remove_temporaries_on_signal. Fixed storage, so the
// handler touches nothing but these bytes and unlink(2). 64 slots: a run has at most three
// outputs (image, preview, report) with two hidden names each; more concurrent writers fall
// back to no registration.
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

// ---- Whose a hidden name is: this host, this process and its start time ----

// Field 22 of /proc/PID/stat (clock ticks after boot), 0 when unreadable. With the PID it
// names one process: a later process with the same PID (after a reboot, in a new container)
// has another start time.
unsigned long long process_start(long pid) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
    std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t close = stat.rfind(')');  // the command name may hold spaces and ')'
    if (close == std::string::npos) return 0;
    std::istringstream fields(stat.substr(close + 1));
    std::string field;
    for (int i = 3; i <= 22 && (fields >> field); ++i)
        if (i == 22) return std::strtoull(field.c_str(), nullptr, 10);
    return 0;
}

// The host name in the characters the pattern allows; a long one is cut and given a hash
// of the whole, so that hosts differing only past the cut still differ.
std::string host_label() {
    char buf[256] = {};
    if (::gethostname(buf, sizeof buf - 1) != 0) buf[0] = '\0';
    std::string host;
    for (const char* c = buf; *c; ++c) host += std::isalnum(static_cast<unsigned char>(*c)) ? *c : '_';
    if (host.empty()) host = "localhost";
    constexpr std::size_t kMax = 20;
    if (host.size() > kMax) {
        std::uint32_t hash = 2166136261u;
        for (const char* c = buf; *c; ++c) hash = (hash ^ static_cast<unsigned char>(*c)) * 16777619u;
        char hex[16];
        std::snprintf(hex, sizeof hex, "_%08x", hash);
        host = host.substr(0, kMax - 9) + hex;
    }
    return host;
}

struct RunToken {
    std::string host;
    long pid = 0;
    unsigned long long start = 0;
    std::string text;  // HOST-PID-START
};

const RunToken& this_run() {
    static const RunToken token = [] {
        RunToken t;
        t.host = host_label();
        t.pid = static_cast<long>(::getpid());
        t.start = process_start(t.pid);
        t.text = t.host + "-" + std::to_string(t.pid) + "-" + std::to_string(t.start);
        return t;
    }();
    return token;
}

std::atomic<unsigned> g_counter{0};

fs::path hidden_name(const fs::path& destination, const char* kind, unsigned n) {
    return destination.parent_path() /
           ("." + destination.filename().string() + ".tripla-" + this_run().text + "-" + std::to_string(n) + "." + kind);
}

fs::path hidden_name(const fs::path& destination, const char* kind) {
    return hidden_name(destination, kind, g_counter++);
}

struct Leftover {
    std::string output_name;  // the NAME of .NAME.tripla-...
    std::string host;
    long pid = 0;
    unsigned long long start = 0;
    std::string kind;
};

bool all_digits(const std::string& s, std::size_t max_digits) {
    return !s.empty() && s.size() <= max_digits &&
           std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
}

// Parses a file name of the pattern; nothing else matches.
std::optional<Leftover> parse_leftover(const std::string& name) {
    if (name.size() < 2 || name[0] != '.') return std::nullopt;
    const std::size_t dot = name.rfind('.');
    Leftover l;
    l.kind = name.substr(dot + 1);
    if (l.kind != "new" && l.kind != "old" && l.kind != "commit") return std::nullopt;
    const std::string rest = name.substr(1, dot - 1);
    const std::size_t mark = rest.rfind(".tripla-");
    if (mark == std::string::npos || mark == 0) return std::nullopt;
    l.output_name = rest.substr(0, mark);
    std::vector<std::string> fields;
    std::string token = rest.substr(mark + 8);
    for (std::size_t at; (at = token.rfind('-')) != std::string::npos && fields.size() < 3;) {
        fields.push_back(token.substr(at + 1));
        token.resize(at);
    }
    if (fields.size() != 3 || !all_digits(fields[0], 10) || !all_digits(fields[1], 20) || !all_digits(fields[2], 10) ||
        token.empty() || !std::all_of(token.begin(), token.end(), [](unsigned char c) { return std::isalnum(c) || c == '_'; }))
        return std::nullopt;
    l.host = token;
    l.start = std::strtoull(fields[1].c_str(), nullptr, 10);
    l.pid = std::strtol(fields[2].c_str(), nullptr, 10);
    return l;
}

enum class Owner { running, gone, other_host };

Owner owner_of(const Leftover& l) {
    if (l.host != this_run().host) return Owner::other_host;
    if (l.pid == this_run().pid && l.start == this_run().start) return Owner::running;
    if (l.pid <= 0 || (::kill(static_cast<pid_t>(l.pid), 0) != 0 && errno == ESRCH)) return Owner::gone;
    return process_start(l.pid) == l.start ? Owner::running : Owner::gone;
}

// ---- The journal of a commit of several files ----

struct Identity {
    bool exists = false;
    dev_t device = 0;
    ino_t inode = 0;
    bool operator==(const Identity& o) const {
        return exists && o.exists && device == o.device && inode == o.inode;
    }
};

Identity identity(const fs::path& p) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0) return {};
    return {true, st.st_dev, st.st_ino};
}

struct JournalEntry {
    bool overwrite = false;
    Identity old_file;  // the destination before the commit (exists false: there was none)
    Identity new_file;
    fs::path destination, staged, backup;  // absolute; backup empty when none was made
};

struct Journal {
    std::vector<JournalEntry> entries;
    std::vector<fs::path> copies;  // one in each output's directory
};

// Paths are written in hex: a name may hold any byte but '/' and NUL, newlines included.
std::string hex_of(const std::string& s) {
    static const char digits[] = "0123456789abcdef";
    std::string out = s.empty() ? "-" : "";
    for (unsigned char c : s) {
        out += digits[c >> 4];
        out += digits[c & 15];
    }
    return out;
}

std::optional<std::string> from_hex(const std::string& s) {
    if (s == "-") return std::string();
    if (s.size() % 2 != 0) return std::nullopt;
    std::string out;
    for (std::size_t i = 0; i < s.size(); i += 2) {
        const auto value = [](char c) { return std::isdigit(static_cast<unsigned char>(c)) ? c - '0' : c - 'a' + 10; };
        if (!std::isxdigit(static_cast<unsigned char>(s[i])) || !std::isxdigit(static_cast<unsigned char>(s[i + 1])))
            return std::nullopt;
        out += static_cast<char>(value(s[i]) * 16 + value(s[i + 1]));
    }
    return out;
}

std::string journal_text(const Journal& j) {
    std::ostringstream out;
    out << "tripla-commit 1\n";
    for (const JournalEntry& e : j.entries)
        out << "file " << e.overwrite << ' ' << e.new_file.device << ' ' << e.old_file.exists << ' '
            << e.old_file.inode << ' ' << e.new_file.inode << ' ' << hex_of(e.destination.string()) << ' '
            << hex_of(e.staged.string()) << ' ' << hex_of(e.backup.string()) << '\n';
    for (const fs::path& c : j.copies) out << "journal " << hex_of(c.string()) << '\n';
    out << "end\n";
    return out.str();
}

std::optional<Journal> parse_journal(const std::string& text) {
    std::istringstream in(text);
    std::string line;
    if (!std::getline(in, line) || line != "tripla-commit 1") return std::nullopt;
    Journal j;
    while (std::getline(in, line)) {
        std::istringstream f(line);
        std::string word;
        f >> word;
        if (word == "end") return j.entries.empty() ? std::nullopt : std::optional<Journal>(j);
        if (word == "journal") {
            std::string hex;
            f >> hex;
            const auto path = from_hex(hex);
            if (!path) return std::nullopt;
            j.copies.emplace_back(*path);
        } else if (word == "file") {
            JournalEntry e;
            unsigned long long device = 0, old_inode = 0, new_inode = 0;
            std::string dest, staged, backup;
            if (!(f >> e.overwrite >> device >> e.old_file.exists >> old_inode >> new_inode >> dest >> staged >> backup))
                return std::nullopt;
            const auto d = from_hex(dest), s = from_hex(staged), b = from_hex(backup);
            if (!d || !s || !b) return std::nullopt;
            e.old_file.device = e.new_file.device = static_cast<dev_t>(device);
            e.old_file.inode = static_cast<ino_t>(old_inode);
            e.new_file = {true, static_cast<dev_t>(device), static_cast<ino_t>(new_inode)};
            e.destination = *d;
            e.staged = *s;
            e.backup = *b;
            j.entries.push_back(e);
        } else {
            return std::nullopt;
        }
    }
    return std::nullopt;  // no "end": not a whole journal
}

// Writes `text` to `path` whole or not at all: first under a hidden `new` name of
// `destination` (so that the next run on it removes a half-written one), flushed, then renamed.
int write_journal_copy(const fs::path& path, const fs::path& destination, const std::string& text) {
    const fs::path tmp = hidden_name(destination, "new");
    register_temporary(tmp.string());
    const int fd = ::open(tmp.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0644);
    int error = fd < 0 ? errno : 0;
    if (fd >= 0) {
        std::size_t done = 0;
        while (error == 0 && done < text.size()) {
            const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) error = n < 0 ? errno : EIO;
            else done += static_cast<std::size_t>(n);
        }
        if (error == 0 && ::fsync(fd) != 0) error = errno;
        ::close(fd);
    }
    if (error == 0 && ::rename(tmp.c_str(), path.c_str()) != 0) error = errno;
    remove_named(tmp.string());
    return error;
}

// Finishes (every new file still there) or undoes one journal's commit, then removes its
// hidden names and the journal. Returns what was done, for the caller's message.
std::string settle_journal(const Journal& j, const std::string& owner) {
    std::string names;
    for (const JournalEntry& e : j.entries) names += (names.empty() ? "" : ", ") + e.destination.string();
    bool forward = true;
    for (const JournalEntry& e : j.entries)
        if (!(identity(e.destination) == e.new_file) && !(identity(e.staged) == e.new_file)) forward = false;
    std::string problem, lost;  // a failed step (retried by the next run); outputs whose old file is gone
    const auto note_error = [&](const std::string& what, const fs::path& p) {
        if (problem.empty()) problem = "cannot " + what + " " + p.string() + ": " + errno_text(errno);
    };
    for (const JournalEntry& e : j.entries) {
        const Identity now = identity(e.destination);
        if (forward) {
            if (now == e.new_file) continue;
            // A file put there since the kill is not replaced: the user's newer file wins.
            if (e.overwrite && (!now.exists || now == e.old_file)) {
                if (::rename(e.staged.c_str(), e.destination.c_str()) != 0) note_error("rename into place", e.destination);
            } else if (!e.overwrite && !now.exists) {
                if (::link(e.staged.c_str(), e.destination.c_str()) != 0) note_error("link into place", e.destination);
            }
        } else if (now == e.new_file) {
            if (!e.backup.empty() && identity(e.backup).exists) {
                if (::rename(e.backup.c_str(), e.destination.c_str()) != 0) note_error("put back", e.destination);
            } else if (!e.old_file.exists) {
                if (::unlink(e.destination.c_str()) != 0) note_error("remove", e.destination);
            } else {
                lost += (lost.empty() ? "" : ", ") + e.destination.string();
            }
        }
    }
    if (!problem.empty())
        return "an interrupted commit of " + owner + " (" + names + "): " + problem + "; its journal " +
               j.copies.front().string() + " is kept for the next run";
    for (const JournalEntry& e : j.entries) {
        ::unlink(e.staged.c_str());
        if (!e.backup.empty()) ::unlink(e.backup.c_str());
        fsync_directory(e.destination);
    }
    for (const fs::path& c : j.copies) ::unlink(c.c_str());
    for (const fs::path& c : j.copies) fsync_directory(c);
    return (forward ? "finished the interrupted commit of " : "undid the interrupted commit of ") + owner + ": " +
           names + (forward ? " are the new files" : " are the files from before it") +
           (lost.empty() ? "" : ", but for " + lost + ", whose old file was not kept (no hard links there)");
}

std::string owner_text(const Leftover& l) {
    return "tripla process " + std::to_string(l.pid) + " on " + l.host;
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
    const fs::path tmp = hidden_name(path, "new");
    register_temporary(tmp.string());
    return tmp;
}

void discard_temporary(const fs::path& tmp) noexcept { remove_named(tmp.string()); }

std::string output_name_problem(const fs::path& destination) {
    const std::string name = destination.filename().string();
    const fs::path dir = directory_of(destination);
    long name_max = ::pathconf(dir.c_str(), _PC_NAME_MAX);
    if (name_max <= 0) name_max = NAME_MAX;
    // The longest hidden name: the journal's, with a counter of the most digits.
    const fs::path longest = hidden_name(destination, "commit", ~0u);
    const std::size_t extra = longest.filename().string().size() - name.size();
    if (name.size() > static_cast<std::size_t>(name_max))
        return "the file name is " + std::to_string(name.size()) + " bytes, over the limit of " +
               std::to_string(name_max) + " of its file system (NAME_MAX)";
    if (name.size() + extra > static_cast<std::size_t>(name_max))
        return "the file name is " + std::to_string(name.size()) + " bytes; tripla first writes it under a hidden name " +
               std::to_string(extra) + " bytes longer (" + longest.filename().string().substr(name.size() + 1) +
               " after the name), over the limit of " + std::to_string(name_max) +
               " of its file system (NAME_MAX): use a name of at most " + std::to_string(name_max - static_cast<long>(extra)) +
               " bytes";
    std::error_code ec;
    const std::size_t absolute = fs::absolute(longest, ec).string().size();
    if (std::max(longest.string().size(), absolute) >= PATH_MAX)
        return "the path (as given, or made absolute) with the hidden name tripla writes first is " +
               std::to_string(std::max(longest.string().size(), absolute)) + " bytes, over the limit of " +
               std::to_string(PATH_MAX - 1) + " (PATH_MAX)";
    return {};
}

PendingFile::PendingFile(fs::path destination, bool overwrite)
    : destination_(std::move(destination)), overwrite_(overwrite) {
    check_replaceable(destination_, overwrite_);
    const fs::path dir = directory_of(destination_);
    fd_ = ::open(dir.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666);
    if (fd_ < 0 && (errno == EOPNOTSUPP || errno == EISDIR || errno == EINVAL)) {
        // No O_TMPFILE on this file system: a hidden named temporary, removed on failure or
        // signal, and after kill -9 by the next run on this output.
        hidden_ = atomic_temp_path(destination_).string();
        fd_ = ::open(hidden_.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0666);
        if (fd_ < 0) {
            const int error = errno;
            remove_named(hidden_);
            hidden_.clear();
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
      hidden_(std::move(o.hidden_)), committed_(o.committed_) {
    o.fd_ = -1;
    o.hidden_.clear();
}

PendingFile::~PendingFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!hidden_.empty() && !committed_) remove_named(hidden_);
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

void PendingFile::stage() {
    if (::fsync(fd_) != 0) {
        const int error = errno;
        fail_file<ImageIoError>(destination_, "cannot flush the file to disk: " + errno_text(error));
    }
    if (!hidden_.empty()) return;
    const fs::path tmp = atomic_temp_path(destination_);
    const int error = link_descriptor(fd_, tmp);
    if (error != 0) {
        remove_named(tmp.string());
        fail_file<ImageIoError>(destination_, "cannot create a temporary name in " +
                                                  directory_of(destination_).string() + ": " + errno_text(error));
    }
    hidden_ = tmp.string();
}

void PendingFile::commit() {
    check_replaceable(destination_, overwrite_);
    if (hidden_.empty() && !overwrite_) {
        if (::fsync(fd_) != 0) {
            const int error = errno;
            fail_file<ImageIoError>(destination_, "cannot flush the file to disk: " + errno_text(error));
        }
        const int error = link_descriptor(fd_, destination_);
        if (error != 0)
            fail_file<ImageIoError>(destination_, error == EEXIST ? std::string("exists; not overwritten")
                                                                  : "cannot create: " + errno_text(error));
    } else {
        stage();
        // Rename when overwriting, otherwise link + unlink, which fails with EEXIST instead
        // of replacing a file that appeared meanwhile.
        if (overwrite_) {
            if (::rename(hidden_.c_str(), destination_.c_str()) != 0) {
                const int error = errno;
                fail_file<ImageIoError>(destination_,
                                        "cannot rename the temporary file into place: " + errno_text(error));
            }
        } else if (::link(hidden_.c_str(), destination_.c_str()) != 0) {
            const int error = errno;
            fail_file<ImageIoError>(destination_, error == EEXIST ? std::string("exists; not overwritten")
                                                                  : "cannot create: " + errno_text(error));
        }
        remove_named(hidden_);
        hidden_.clear();
    }
    fsync_directory(destination_);
    committed_ = true;
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
}

void commit_together(std::span<PendingFile> files) {
    if (files.empty()) return;
    if (files.size() == 1) {
        files[0].commit();
        return;
    }
    std::vector<JournalEntry> entries(files.size());
    std::vector<fs::path> backups;  // registered for the signal handler until the journal exists
    std::vector<fs::path> journals;
    std::vector<fs::path> directories;
    const auto forget_hidden_names = [&] {
        for (PendingFile& f : files) unregister_temporary(f.hidden_);
        for (const fs::path& b : backups) unregister_temporary(b.string());
    };
    // Before the journal: nothing visible has changed; remove the hidden names and rethrow.
    const auto abandon = [&] {
        for (PendingFile& f : files) {
            if (!f.hidden_.empty()) remove_named(f.hidden_);
            f.hidden_.clear();
        }
        for (const fs::path& b : backups) remove_named(b.string());
        for (const fs::path& j : journals) ::unlink(j.c_str());
    };
    try {
        for (std::size_t i = 0; i < files.size(); ++i) {
            PendingFile& f = files[i];
            f.stage();
            JournalEntry& e = entries[i];
            std::error_code ec;
            e.overwrite = f.overwrite_;
            e.destination = fs::absolute(f.destination_, ec);
            e.staged = fs::absolute(f.hidden_, ec);
            e.new_file = identity(f.hidden_);
            const fs::path dir = directory_of(f.destination_);
            if (std::find(directories.begin(), directories.end(), dir) == directories.end()) directories.push_back(dir);
            // A copy of the journal beside every output, so that the next run on any one of
            // them finds it.
            journals.push_back(fs::absolute(hidden_name(f.destination_, "commit"), ec));
        }
        for (std::size_t i = 0; i < files.size(); ++i) {
            PendingFile& f = files[i];
            JournalEntry& e = entries[i];
            check_replaceable(f.destination_, f.overwrite_);
            e.old_file = identity(f.destination_);
            if (!e.old_file.exists) continue;
            // The old file stays reachable under a hidden name until the new set is in place.
            const fs::path backup = hidden_name(f.destination_, "old");
            register_temporary(backup.string());
            if (::link(f.destination_.c_str(), backup.c_str()) != 0) {
                const int error = errno;
                unregister_temporary(backup.string());
                if (error != EPERM && error != EOPNOTSUPP && error != EMLINK && error != ENOSYS)
                    fail_file<ImageIoError>(f.destination_, "cannot keep the old file under a hidden name while "
                                                            "replacing it: " + errno_text(error));
                // A file system without hard links: this file is replaced without a way
                // back, so it goes last, after every file that can still be put back.
                continue;
            }
            backups.push_back(backup);
            std::error_code ec;
            e.backup = fs::absolute(backup, ec);
        }
        for (const fs::path& d : directories) fsync_directory_itself(d);
        const std::string text = journal_text({entries, journals});
        // From the first journal on, the hidden names belong to the next run's recovery: a
        // signal must not remove some of them.
        forget_hidden_names();
        for (std::size_t i = 0; i < files.size(); ++i)
            if (const int error = write_journal_copy(journals[i], files[i].destination_, text); error != 0)
                fail_file<ImageIoError>(files[i].destination_,
                                        "cannot write the journal of the commit: " + errno_text(error));
    } catch (...) {
        abandon();
        throw;
    }

    std::vector<std::size_t> order;
    for (int pass = 0; pass < 2; ++pass)
        for (std::size_t i = 0; i < files.size(); ++i)
            if ((entries[i].old_file.exists && entries[i].backup.empty()) == (pass == 1)) order.push_back(i);
    for (std::size_t step = 0; step < order.size(); ++step) {
        const std::size_t i = order[step];
        PendingFile& f = files[i];
        const bool placed = f.overwrite_ ? ::rename(f.hidden_.c_str(), f.destination_.c_str()) == 0
                                         : ::link(f.hidden_.c_str(), f.destination_.c_str()) == 0;
        if (placed) continue;
        const int error = errno;
        const std::string reason = f.overwrite_ ? "cannot rename the temporary file into place: " + errno_text(error)
                                  : error == EEXIST ? std::string("exists; not overwritten")
                                                    : "cannot create: " + errno_text(error);
        // Put back what was replaced already, newest first.
        std::string undo_problem, not_undone;
        bool undo_failed = false;  // then the journal stays, for the next run to finish the undoing
        for (std::size_t done = step; done-- > 0;) {
            const std::size_t k = order[done];
            const JournalEntry& e = entries[k];
            const char* back = files[k].destination_.c_str();
            if (e.old_file.exists && e.backup.empty()) {
                not_undone += (not_undone.empty() ? "" : ", ") + files[k].destination_.string();
                continue;
            }
            const bool undone = !e.backup.empty() ? ::rename(e.backup.c_str(), back) == 0 : ::unlink(back) == 0;
            if (!undone && !undo_failed) {
                undo_failed = true;
                undo_problem = "; putting back " + files[k].destination_.string() + " failed too (" +
                               errno_text(errno) + "): its journal " + journals.front().string() +
                               " is kept, and the next tripla run on these outputs finishes putting the old files back";
            }
        }
        if (!not_undone.empty())
            undo_problem += "; already replaced and not put back, since their file system made no second name "
                            "for the old file: " + not_undone;
        if (!undo_failed) {
            for (PendingFile& p : files) {
                ::unlink(p.hidden_.c_str());
                p.hidden_.clear();
            }
            for (const fs::path& b : backups) ::unlink(b.c_str());
            for (const fs::path& d : directories) fsync_directory_itself(d);
            for (const fs::path& j : journals) ::unlink(j.c_str());
        } else {
            for (PendingFile& p : files) p.committed_ = true;  // the destructors leave the names to the journal
        }
        fail_file<ImageIoError>(f.destination_, reason + (undo_problem.empty() && step > 0
                                                              ? "; the outputs already replaced were put back"
                                                              : undo_problem));
    }
    // Every new file is in place: the hidden names go first and the journals last, so that a
    // kill in between leaves a journal whose commit is complete.
    for (PendingFile& f : files) {
        ::unlink(f.hidden_.c_str());
        f.hidden_.clear();
        f.committed_ = true;
        if (f.fd_ >= 0) ::close(f.fd_);
        f.fd_ = -1;
    }
    for (const fs::path& b : backups) ::unlink(b.c_str());
    for (const fs::path& d : directories) fsync_directory_itself(d);
    for (const fs::path& j : journals) ::unlink(j.c_str());
    for (const fs::path& d : directories) fsync_directory_itself(d);
}

std::vector<std::string> recover_interrupted_outputs(const std::vector<fs::path>& paths) {
    std::vector<std::string> notes;
    std::vector<std::pair<fs::path, std::string>> seen;  // directory, output name
    std::vector<std::pair<fs::path, Leftover>> found;
    std::vector<std::pair<std::string, std::string>> removed;  // owner, the files removed
    for (const fs::path& path : paths) {
        if (path.empty() || path.filename().empty()) continue;
        const fs::path dir = directory_of(path);
        const std::string output = path.filename().string();
        if (std::find(seen.begin(), seen.end(), std::make_pair(dir, output)) != seen.end()) continue;
        seen.emplace_back(dir, output);
        DIR* d = ::opendir(dir.c_str());
        if (d == nullptr) continue;
        while (const dirent* entry = ::readdir(d)) {
            const std::string name = entry->d_name;
            if (auto l = parse_leftover(name); l && l->output_name == output) found.emplace_back(dir / name, *l);
        }
        ::closedir(d);
    }
    // Journals first: they decide what the other hidden names of their commits become.
    std::stable_partition(found.begin(), found.end(), [](const auto& f) { return f.second.kind == "commit"; });
    for (const auto& [file, leftover] : found) {
        struct stat st {};
        if (::lstat(file.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;  // settled meanwhile, or not ours
        const Owner owner = owner_of(leftover);
        if (owner == Owner::running) continue;
        if (owner == Owner::other_host) {
            notes.push_back(file.string() + ": left by " + owner_text(leftover) +
                            ", which cannot be checked from this host; not touched (remove it by hand once no "
                            "tripla runs there)");
            continue;
        }
        if (leftover.kind == "commit") {
            std::ifstream in(file);
            const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
            const std::optional<Journal> journal = parse_journal(text);
            if (!journal) {
                notes.push_back(file.string() + ": the journal of an interrupted commit cannot be read; not touched");
                continue;
            }
            notes.push_back(settle_journal(*journal, owner_text(leftover)));
        } else if (::unlink(file.c_str()) == 0) {
            const std::string owner_name = owner_text(leftover);
            auto it = std::find_if(removed.begin(), removed.end(), [&](const auto& r) { return r.first == owner_name; });
            if (it == removed.end()) it = removed.insert(removed.end(), {owner_name, {}});
            it->second += (it->second.empty() ? "" : ", ") + file.string();
        }
    }
    for (const auto& [owner_name, files] : removed)
        notes.push_back("removed what " + owner_name + ", which is gone, left unfinished: " + files);
    return notes;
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
