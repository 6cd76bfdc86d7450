#include "output.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "image/exr_io.h"
#include "image/exr_regions.h"

namespace tripla::app {

namespace fs = std::filesystem;

namespace {

// The file a path names: its absolute, normalised form with symlinks resolved as far as
// they exist, and (for an existing file) its device and inode, so a hard link, a symlink or
// "./x" vs "x" still count as the same file.
struct FileIdentity {
    std::string path;
    bool exists = false;
    dev_t device = 0;
    ino_t inode = 0;
};

FileIdentity identity_of(const std::string& path) {
    FileIdentity id;
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(fs::absolute(path, ec), ec);
    id.path = ec ? path : canonical.string();
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0) {
        id.exists = true;
        id.device = st.st_dev;
        id.inode = st.st_ino;
    }
    return id;
}

bool same_file(const FileIdentity& a, const FileIdentity& b) {
    return a.path == b.path || (a.exists && b.exists && a.device == b.device && a.inode == b.inode);
}

// Can a file be created beside `output`? Tried for real with an unnamed O_TMPFILE, which
// leaves nothing behind (root passes access(2) checks on read-only or /proc directories
// that then refuse the file).
std::string directory_problem(const fs::path& output) {
    const fs::path dir = output.has_parent_path() ? output.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) return "the directory " + dir.string() + " does not exist";
    const int fd = ::open(dir.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0600);
    if (fd >= 0) {
        ::close(fd);
        return {};
    }
    const int error = errno;
    if (error != EOPNOTSUPP && error != EISDIR && error != EINVAL)
        return "cannot create a file in " + dir.string() + ": " + std::strerror(error);
    // No O_TMPFILE here (or a pseudo file system such as /proc): a named probe, removed at
    // once (and by the signal handler, atomic_temp_path registers it; after kill -9, by the
    // next run on this output).
    const fs::path probe = atomic_temp_path(output);
    const int named = ::open(probe.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0600);
    const int named_error = errno;
    if (named >= 0) ::close(named);
    discard_temporary(probe);
    if (named < 0) return "cannot create a file in " + dir.string() + ": " + std::strerror(named_error);
    return {};
}

}  // namespace

std::string check_outputs(const std::vector<OutputPath>& outputs,
                          const std::vector<std::string>& inputs, bool force) {
    // What a killed run left beside these files is settled first, so that the checks below
    // see the outputs as they now are.
    std::vector<fs::path> settle;
    for (const OutputPath& o : outputs)
        if (!o.path.empty()) settle.emplace_back(o.path);
    settle.insert(settle.end(), inputs.begin(), inputs.end());
    for (const std::string& note : recover_interrupted_outputs(settle))
        std::fprintf(stderr, "tripla: note: %s\n", note.c_str());
    std::vector<FileIdentity> ids;
    for (const OutputPath& o : outputs) {
        if (o.path.empty()) {
            ids.emplace_back();
            continue;
        }
        const std::string name = o.option + " " + o.path;
        const FileIdentity id = identity_of(o.path);
        for (std::size_t k = 0; k < ids.size(); ++k)
            if (!outputs[k].path.empty() && same_file(id, ids[k]))
                return name + ": the same file as " + outputs[k].option + " " + outputs[k].path +
                       "; give each output its own name";
        for (const std::string& in : inputs)
            if (same_file(id, identity_of(in)))
                return name + ": the same file as the input " + in + "; it would be overwritten";
        ids.push_back(id);
        if (o.image && !has_image_writer(o.path))
            return name + ": no image writer for the extension '" + fs::path(o.path).extension().string() +
                   "' (use .png)";
        const fs::path p(o.path);
        if (const std::string why = output_name_problem(p); !why.empty()) return name + ": " + why;
        if (const std::string why = directory_problem(p); !why.empty()) return name + ": " + why;
        try {
            check_replaceable(p, force);
        } catch (const std::exception& e) {
            std::string why = e.what();
            if (why.rfind(o.path + ": ", 0) == 0) why = why.substr(o.path.size() + 2);
            if (why == "exists; not overwritten") why = "exists already (use --force to replace it)";
            return name + ": " + why;
        }
    }
    return {};
}

void write_outputs(const std::vector<EncodedOutput>& outputs, bool force) {
    std::vector<PendingFile> files;
    files.reserve(outputs.size());
    for (const EncodedOutput& o : outputs) {
        files.emplace_back(o.path, force);
        files.back().write(o.bytes);
    }
    commit_together(files);
}

std::vector<EncodedOutput> encode_images(const CliOptions& o, const RenderResult& r,
                                         const RenderProvenance& provenance) {
    const RenderPart part = render_part(r, provenance);
    std::vector<EncodedOutput> out;
    out.push_back({o.output, encode_render_part(o.output, part)});
    if (!o.preview.empty()) out.push_back({o.preview, encode_preview(o.preview, part.image)});
    return out;
}

}  // namespace tripla::app
