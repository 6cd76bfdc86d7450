#include "image/oiio_module.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>

namespace tripla::detail {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> module_candidates() {
    std::vector<std::string> paths;
    if (const char* env = std::getenv("TRIPLA_OIIO_MODULE"); env && *env) {
        paths.emplace_back(env);
        return paths;  // an explicit choice is not second-guessed
    }
#ifdef TRIPLA_OIIO_MODULE_PATH
    paths.emplace_back(TRIPLA_OIIO_MODULE_PATH);
#endif
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) paths.push_back((exe.parent_path() / "libtripla_oiio.so").string());
    return paths;
}

const OiioCodecs* load() {
    std::string reasons;
    for (const std::string& path : module_candidates()) {
        // RTLD_LOCAL: OpenImageIO's symbols stay private to the module.
        void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            reasons += "\n  " + path + ": " + dlerror();
            continue;
        }
        using Entry = const OiioCodecs* (*)();
        const auto entry = reinterpret_cast<Entry>(dlsym(handle, "tripla_oiio_codecs"));
        const OiioCodecs* codecs = entry ? entry() : nullptr;
        if (codecs && codecs->abi_version == kOiioCodecsAbi) return codecs;
        reasons += "\n  " + path + ": not a tripla OpenImageIO module of this version";
        dlclose(handle);
    }
    throw std::runtime_error("cannot load the OpenImageIO module (libtripla_oiio.so), needed "
                             "for PNG/JPEG images; tried:" + reasons);
}

}  // namespace

const OiioCodecs& oiio_codecs() {
    static std::once_flag once;
    static const OiioCodecs* codecs = nullptr;
    std::call_once(once, [] { codecs = load(); });
    return *codecs;
}

}  // namespace tripla::detail
