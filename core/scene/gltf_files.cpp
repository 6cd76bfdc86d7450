// tinygltf's file and image callbacks. Images are not decoded by tinygltf (its stb build):
// the image callback keeps the encoded bytes and scene/gltf_materials.cpp decodes them with
// OpenImageIO.
#include "scene/gltf_files.h"

#include <algorithm>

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

// tinygltf tries the base directory, then "." (the working directory); only the first is
// the glTF spec's resolution of a relative URI.
bool external_exists(const std::string& path, void* user) {
    const auto& r = *static_cast<const FileReads*>(user);
    if (!r.prefix.empty() && path.rfind(r.prefix, 0) != 0) return false;
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0;  // any type: the read names what is wrong with it
}

// tinygltf's default runs wordexp(3) on the URI (shell expansion of `~` and `$VAR`): not
// for names that come from a file.
std::string external_path(const std::string& path, void*) { return path; }

bool read_external(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                   void* user) {
    auto& r = *static_cast<FileReads*>(user);
    const std::string name = one_line(path.substr(std::min(r.prefix.size(), path.size())), 200);
    // The size is charged before the read, so a large file is refused without reading it.
    struct stat st {};
    const std::uint64_t size =
        ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) ? static_cast<std::uint64_t>(st.st_size) : 0;
    try {
        r.budget->reserve(size, "file '" + name + "'");
    } catch (const MemoryBudgetError& e) {
        r.budget_error = e.what();
        if (err) *err = "over the memory limit";
        return false;
    }
    std::string why;
    if (!try_read_regular_file(path, r.options->max_file_bytes, *out, why)) {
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

}  // namespace tripla::detail
