// glTF 2.0 -> Scene. tinygltf parses the JSON and resolves buffers; everything it leaves
// unchecked (indices into arrays, byte ranges, value ranges, the node graph) is checked
// before use, so a malformed file becomes one SceneError. The steps live in their own
// files: the file callbacks (gltf_files.cpp), the compressed meshes' decoding
// (gltf_mesh_compression.cpp), the extension check, the materials, the node walk,
// instancing and the primitives (gltf_*.cpp, declared in gltf_context.h).
#include "scene/gltf_load.h"

#include <tiny_gltf.h>

#include <sys/stat.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <sstream>

#include "io/message_text.h"
#include "io/regular_file.h"
#include "scene/gltf_context.h"
#include "scene/gltf_files.h"
#include "scene/gltf_json_check.h"
#include "scene/gltf_mesh_compression.h"
#include "scene/scene_hash.h"

namespace tripla {

namespace {

// tinygltf joins its messages with '\n'; one line each, without the trailing newline.
std::vector<std::string> split_lines(const std::string& s) {
    std::vector<std::string> out;
    std::istringstream in(s);
    for (std::string line; std::getline(in, line);)
        if (!line.empty()) out.push_back(line);
    return out;
}

// tinygltf quotes image names and URIs into its messages as they are and ends each message
// with '\n', so a name holding a newline would split its message in two; each such name is
// escaped in place first (the lines are escaped whole afterwards).
void escape_names(std::string& text, const tinygltf::Model& model) {
    std::vector<std::string> names;
    const auto add = [&](const std::string& n) {
        if (n.find_first_of("\r\n") != std::string::npos) names.push_back(n);
    };
    for (const tinygltf::Image& i : model.images) {
        add(i.name);
        add(i.uri);
        add(detail::decoded_uri(i.uri));
    }
    for (const tinygltf::Buffer& b : model.buffers) {
        add(b.name);
        add(b.uri);
        add(detail::decoded_uri(b.uri));
    }
    std::sort(names.begin(), names.end(), [](const std::string& a, const std::string& b) { return a.size() > b.size(); });
    for (const std::string& n : names) {
        const std::string escaped = printable(n, n.size() * 4 + 1);
        for (std::size_t at = text.find(n); at != std::string::npos; at = text.find(n, at + escaped.size()))
            text.replace(at, n.size(), escaped);
    }
}

/// --shading (scene/shading_convention.h), stored where shading reads it: each material's
/// diffuse model, its volume, and each spot's falloff (the default material included).
void apply_shading_convention(Scene& scene, ShadingConvention c) {
    scene.shading = c;
    const bool cycles = c == ShadingConvention::cycles;
    for (Material& m : scene.materials) {
        m.diffuse_model = cycles ? DiffuseModel::burley : DiffuseModel::gltf_lambert;
        m.layer_model = cycles ? LayerModel::cycles : LayerModel::gltf;
        m.specular_masking = cycles ? SpecularMasking::separable : SpecularMasking::height_correlated;
        // Cycles refracts a transmitting mesh as a solid: the thickness only marks "not
        // thin-walled" (material.h), and without KHR_materials_volume nothing absorbs.
        if (cycles && m.has_transmission() && m.thin_walled()) m.thickness = 1.0f;
    }
    for (PunctualLight& l : scene.lights) l.spot_falloff = cycles ? SpotFalloff::cycles : SpotFalloff::gltf;
}

Scene build_scene(const tinygltf::Model& model, const LoadOptions& options, MemoryBudget& budget) {
    Scene scene;
    detail::GltfContext cx(model, options, scene);
    cx.budget = &budget;
    scene.light_units = options.light_units;
    detail::check_extensions(cx);
    if (model.scenes.empty()) detail::fail("the file has no scene");
    int scene_index = model.defaultScene;
    if (scene_index < 0) scene_index = 0;
    if (static_cast<std::size_t>(scene_index) >= model.scenes.size())
        detail::fail("default scene " + std::to_string(model.defaultScene) +
                     " does not exist (the file has " + std::to_string(model.scenes.size()) +
                     " scenes)");
    cx.load_materials();
    // TEXCOORD_1.. are stored up to the highest set a material reads (scene.h).
    for (std::uint32_t k = kMaxUvSets - 1; k >= 1; --k)
        if (cx.scene_uv_sets & (1u << k)) {
            scene.extra_uv_sets.resize(k);
            break;
        }
    std::vector<detail::MeshDraw> draws;
    detail::walk_scene(cx, scene_index, draws);
    detail::add_mesh_draws(cx, draws);
    if (scene.triangles.empty())
        detail::fail("scene " + std::to_string(scene_index) + " contains no triangles");
    cx.finish();
    apply_shading_convention(scene, options.shading);
    return scene;
}

// The model tinygltf parses from the file's bytes, every external file read through
// `reads`; its errors become one SceneError and its warnings are left in `warn`.
tinygltf::Model parse_gltf(std::span<const unsigned char> bytes, const std::string& base,
                           detail::FileReads& reads, std::string& warn) {
    tinygltf::TinyGLTF loader;
    detail::use_checked_files(loader, reads);
    tinygltf::Model model;
    std::string err;
    const bool glb = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
    const auto size = static_cast<unsigned int>(bytes.size());
    const bool ok =
        glb ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), size, base)
            : loader.LoadASCIIFromString(&model, &err, &warn,
                                         reinterpret_cast<const char*>(bytes.data()), size, base);
    if (!reads.budget_error.empty()) throw MemoryBudgetError(reads.budget_error);
    if (!reads.refused.empty()) detail::fail(reads.refused);
    escape_names(err, model);
    escape_names(warn, model);
    detail::assign_roles(reads, model);
    const std::vector<std::string> errors = split_lines(err);
    if (!ok || !errors.empty()) {
        std::string msg;
        for (const std::string& e : errors) msg += (msg.empty() ? "" : "; ") + e;
        detail::fail(msg.empty() ? "tinygltf could not parse the file" : msg);
    }
    return model;
}

Scene load_with_budget(std::span<const unsigned char> bytes, const std::string& name,
                       const std::filesystem::path& base_dir, const LoadOptions& options,
                       MemoryBudget& budget) {
    try {
        if (bytes.size() > std::numeric_limits<unsigned int>::max())
            detail::fail("larger than 4 GiB, which tinygltf cannot read");
        detail::check_gltf_json(bytes, budget);
        detail::FileReads reads;
        reads.options = &options;
        reads.budget = &budget;
        reads.hash = fnv1a64(bytes);
        const std::string base = base_dir.string();
        reads.prefix = base.empty() || base.back() == '/' ? base : base + "/";
        reads.root = detail::resolved_folder(base);
        std::string warn;
        tinygltf::Model model;
        {
            std::vector<unsigned char> prepared = detail::prepare_compressed_meshes(bytes, budget);
            model = parse_gltf(prepared.empty() ? bytes : std::span<const unsigned char>(prepared), base, reads,
                               warn);
            budget.release(prepared.size());
        }
        std::vector<std::string> decode_warnings;
        detail::decode_compressed_meshes(model, budget, decode_warnings);
        Scene scene = build_scene(model, options, budget);
        std::vector<std::string> parse_warnings = split_lines(warn);
        for (std::string& w : decode_warnings) parse_warnings.push_back(std::move(w));
        for (std::string& w : parse_warnings) w = one_line(w, 300);
        scene.warnings.insert(scene.warnings.begin(), parse_warnings.begin(),
                              parse_warnings.end());
        scene.source = name;
        scene.content_hash = reads.hash;
        scene.input_files = std::move(reads.files);
        scene.estimated_bytes = budget.peak();
        return scene;
    } catch (const MemoryBudgetError& e) {
        throw MemoryBudgetError(name + ": " + one_line(e.what(), 400));
    } catch (const SceneError& e) {
        // The detail may quote the file (a parser's "last read: '...'"): one short line.
        throw SceneError(name + ": " + one_line(e.what(), 400));
    } catch (const std::bad_alloc&) {
        throw SceneError(name + ": out of memory while loading (estimated " +
                         format_bytes(budget.used()) + " so far)");
    } catch (const std::length_error& e) {
        throw SceneError(name + ": too large to load (" + e.what() + ")");
    }
}

}  // namespace

Scene load_gltf_from_memory(std::span<const unsigned char> bytes, const std::string& name,
                            const std::filesystem::path& base_dir, const LoadOptions& options) {
    MemoryBudget budget(options.max_memory_bytes);
    return load_with_budget(bytes, name, base_dir, options, budget);
}

Scene load_gltf(const std::filesystem::path& file, const LoadOptions& options) {
    std::vector<unsigned char> bytes;
    std::string why;
    const std::uint64_t limit = std::min(options.max_file_bytes, options.max_memory_bytes);
    if (!try_read_regular_file(file, limit, bytes, why)) fail_file(file, why);
    MemoryBudget budget(options.max_memory_bytes);
    budget.reserve(bytes.size(), file.string());
    Scene scene = load_with_budget(bytes, file.string(), file.parent_path(), options, budget);
    if (struct stat st {}; ::stat(file.c_str(), &st) == 0)
        scene.input_files.insert(scene.input_files.begin(),
                                 {SceneInputFile::Role::scene, file.string(), static_cast<std::uint64_t>(st.st_dev),
                                  static_cast<std::uint64_t>(st.st_ino)});
    return scene;
}

}  // namespace tripla
