// tinygltf's file and image callbacks. Images are not decoded by tinygltf (its stb build):
// the image callback keeps the encoded bytes and scene/gltf_materials.cpp decodes them with
// OpenImageIO.
#include "scene/gltf_files.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include <sys/stat.h>

#include "io/message_text.h"
#include "io/regular_file.h"

namespace tripla::detail {

namespace {

bool keep_image_bytes(tinygltf::Image* image, int, std::string*, std::string*, int, int,
                      const unsigned char* bytes, int size, void*) {
    // Decoding is deferred to OpenImageIO (gltf_materials.cpp) and done only for images a
    // material uses, with the colour space that use implies. For an image in a bufferView,
    // tinygltf 2.7 passes bufferView.byteOffset/byteLength without checking them against the
    // buffer (found by tests/unit/scene/fuzz_gltf.cpp), so those bytes are not touched here;
    // gltf_materials.cpp reads them through the checked view_bytes instead.
    if (image->bufferView == -1) image->image.assign(bytes, bytes + size);
    image->width = image->height = image->component = 0;
    image->as_is = true;
    return true;
}

// Why `path` (the folder's prefix, then `uri`) is refused for leading outside the scene's
// folder, or empty. The URI is checked as written (after tinygltf's decoding, so "..%2F" is
// "../"), then as resolved: realpath(3) follows every symlink, so a link inside the folder
// that points outside it is refused too. A target that is not a regular file (a link to
// /dev/zero) is left to the read, which names its type; /proc files are regular files, so
// a link into /proc is refused here. A path that does not exist is not refused here:
// tinygltf reports it as not found.
std::string outside_folder(const FileReads& r, const std::string& uri, const std::string& path,
                           std::string* resolved) {
    const std::string quoted = "uri '" + printable(uri) + "'";
    if (uri.find('\0') != std::string::npos) return quoted + " holds a NUL byte; refused";
    const std::filesystem::path relative = std::filesystem::path(uri).lexically_normal();
    if (relative.is_absolute() || (!relative.empty() && *relative.begin() == ".."))
        return quoted + " leads outside the scene's folder; refused";
    char* real = ::realpath(path.c_str(), nullptr);
    if (real == nullptr) return {};
    const std::string target = real;
    std::free(real);
    if (resolved) *resolved = target;
    struct stat st {};
    if (::stat(target.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return {};
    if (r.root.empty())
        return quoted + ": the scene's folder cannot be resolved, so nothing outside it can be told apart; refused";
    const bool inside = target.size() > r.root.size() && target.compare(0, r.root.size(), r.root) == 0 &&
                        (r.root.back() == '/' || target[r.root.size()] == '/');
    if (!inside)
        return quoted + " resolves to " + printable(target, 200) + ", outside the scene's folder " +
               printable(r.root, 200) + " (symlinks are followed only within it); refused";
    return {};
}

// tinygltf tries the base directory, then "." (the working directory); only the first is
// the glTF spec's resolution of a relative URI.
bool external_exists(const std::string& path, void* user) {
    auto& r = *static_cast<FileReads*>(user);
    if (!r.prefix.empty() && path.rfind(r.prefix, 0) != 0) return false;
    if (const std::string why = outside_folder(r, path.substr(r.prefix.size()), path, nullptr); !why.empty()) {
        if (r.refused.empty()) r.refused = why;
        return false;  // tinygltf adds "File not found"; the load reports `refused` instead
    }
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0;  // any type: the read names what is wrong with it
}

// tinygltf's default runs wordexp(3) on the URI (shell expansion of `~` and `$VAR`): not
// for names that come from a file.
std::string external_path(const std::string& path, void*) { return path; }

bool read_external(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                   void* user) {
    auto& r = *static_cast<FileReads*>(user);
    const std::string uri = path.substr(std::min(r.prefix.size(), path.size()));
    const std::string name = one_line(uri, 200);
    // Checked again (external_exists saw the same path), and the resolved path is what is
    // opened, so the file read is the one checked unless the folder changes in between.
    std::string resolved = path;
    if (const std::string why = outside_folder(r, uri, path, &resolved); !why.empty()) {
        if (r.refused.empty()) r.refused = why;
        if (err) *err = "outside the scene's folder";
        return false;
    }
    // The size is charged before the read, so a large file is refused without reading it.
    struct stat st {};
    const bool exists = ::stat(resolved.c_str(), &st) == 0;
    if (exists)
        r.files.push_back({SceneInputFile::Role::other, uri, static_cast<std::uint64_t>(st.st_dev),
                           static_cast<std::uint64_t>(st.st_ino)});
    const std::uint64_t size = exists && S_ISREG(st.st_mode) ? static_cast<std::uint64_t>(st.st_size) : 0;
    try {
        r.budget->reserve(size, "file '" + name + "'");
    } catch (const MemoryBudgetError& e) {
        r.budget_error = e.what();
        if (err) *err = "over the memory limit";
        return false;
    }
    std::string why;
    if (!try_read_regular_file(resolved, r.options->max_file_bytes, *out, why)) {
        if (err) *err = why;
        return false;
    }
    r.hash = fnv1a64({reinterpret_cast<const unsigned char*>(name.c_str()), name.size() + 1}, r.hash);
    r.hash = fnv1a64(*out, r.hash);
    return true;
}

bool refuse_write(std::string* err, const std::string&, const std::vector<unsigned char>&,
                  void*) {
    if (err) *err = "tripla never writes through tinygltf";
    return false;
}

}  // namespace

void use_checked_files(tinygltf::TinyGLTF& loader, FileReads& reads) {
    loader.SetImageLoader(&keep_image_bytes, nullptr);
    tinygltf::FsCallbacks files{};
    files.FileExists = &external_exists;
    files.ExpandFilePath = &external_path;
    files.ReadWholeFile = &read_external;
    files.WriteWholeFile = &refuse_write;
    files.user_data = &reads;
    loader.SetFsCallbacks(files);
}

std::string resolved_folder(const std::string& base_dir) {
    char* real = ::realpath(base_dir.empty() ? "." : base_dir.c_str(), nullptr);
    if (real == nullptr) return {};
    std::string folder = real;
    std::free(real);
    return folder;
}

std::string decoded_uri(const std::string& uri) {
    const auto hex = [](char c) -> unsigned {
        if (c >= '0' && c <= '9') return static_cast<unsigned>(c - '0');
        if (c >= 'a' && c <= 'f') return static_cast<unsigned>(c - 'a' + 10);
        if (c >= 'A' && c <= 'F') return static_cast<unsigned>(c - 'A' + 10);
        return 0;
    };
    std::string out;
    for (std::size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '+') {
            out += ' ';
        } else if (uri[i] == '%' && uri.size() > i + 2) {
            out += static_cast<char>((hex(uri[i + 1]) << 4) | hex(uri[i + 2]));
            i += 2;
        } else {
            out += uri[i];
        }
    }
    return out;
}

void assign_roles(FileReads& reads, const tinygltf::Model& model) {
    const auto mark = [&](const std::string& uri, SceneInputFile::Role role) {
        if (uri.empty() || uri.rfind("data:", 0) == 0) return;
        const std::string name = decoded_uri(uri);
        for (SceneInputFile& f : reads.files)
            if (f.role == SceneInputFile::Role::other && f.name == name) f.role = role;
    };
    for (const tinygltf::Buffer& b : model.buffers) mark(b.uri, SceneInputFile::Role::buffer);
    for (const tinygltf::Image& i : model.images) mark(i.uri, SceneInputFile::Role::image);
}

}  // namespace tripla::detail
