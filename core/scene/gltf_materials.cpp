// Materials and textures of the glTF loader: glTF 2.0 spec section 3.9 plus
// KHR_materials_emissive_strength and KHR_materials_specular (factors), and the image a texture's
// EXT_texture_webp or KHR_texture_basisu leaves to decode; normalTexture, the layers and
// the transmission extensions are in gltf_material_extensions.cpp. Factors outside
// their ranges are clamped with a warning; non-finite ones are errors.
#include <algorithm>
#include <string>
#include <vector>

#include "scene/gltf_context.h"

namespace tripla::detail {

namespace {

// v as n finite numbers (the default when empty, as tinygltf leaves absent arrays empty).
std::vector<double> factors(const std::vector<double>& v, std::vector<double> fallback,
                            const std::string& what) {
    if (v.empty()) return fallback;
    if (v.size() != fallback.size() ||
        !std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); }))
        fail(what + " must be " + std::to_string(fallback.size()) + " finite numbers");
    return v;
}

Wrap wrap_mode(int code, const std::string& what) {
    switch (code) {
        case TINYGLTF_TEXTURE_WRAP_REPEAT:
            return Wrap::repeat;
        case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE:
            return Wrap::clamp_to_edge;
        case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT:
            return Wrap::mirrored_repeat;
        default:
            fail(what + ": wrap mode " + std::to_string(code) + " is not a glTF wrap mode");
    }
}

// Bit k: a texture of m reads TEXCOORD_k. Every texture a material reads is listed here
// with its mapping; a texture added to Material must be too, or its uv set is not stored.
std::uint32_t uv_sets_of(const Material& m) {
    std::uint32_t sets = 0;
    const auto add = [&](std::int32_t texture, const TextureMapping& mapping) {
        if (texture >= 0 && mapping.uv_set < kMaxUvSets) sets |= 1u << mapping.uv_set;
    };
    add(m.base_color_texture, m.base_color_mapping);
    add(m.metallic_roughness_texture, m.metallic_roughness_mapping);
    add(m.emissive_texture, m.emissive_mapping);
    add(m.normal_texture, m.normal_mapping);
    add(m.transmission_texture, m.transmission_mapping);
    add(m.clearcoat_texture, m.clearcoat_mapping);
    add(m.clearcoat_roughness_texture, m.clearcoat_roughness_mapping);
    add(m.clearcoat_normal_texture, m.clearcoat_normal_mapping);
    add(m.sheen_color_texture, m.sheen_color_mapping);
    add(m.sheen_roughness_texture, m.sheen_roughness_mapping);
    return sets;
}

bool lists(const std::vector<std::string>& names, const char* name) {
    return std::find(names.begin(), names.end(), name) != names.end();
}

// The image a texture decodes and the image types it may be: EXT_texture_webp's source
// when OpenImageIO reads WebP (else the texture's own source, the fallback, with a
// warning); for KHR_texture_basisu, which nothing here decodes, the texture's own source
// (check_extensions has said so once).
struct TextureSource {
    int image = -1;
    TextureImageTypes types = TextureImageTypes::png_jpeg;
};
TextureSource texture_source(GltfContext& cx, const tinygltf::Texture& tex, const std::string& tname) {
    const auto webp = tex.extensions.find("EXT_texture_webp");
    if (webp == tex.extensions.end()) return {tex.source, TextureImageTypes::png_jpeg};
    const tinygltf::Value& ext = webp->second;
    if (!ext.IsObject() || !ext.Has("source") || !ext.Get("source").IsInt())
        fail(tname + " EXT_texture_webp: 'source' must be an image index");
    const int source = ext.Get("source").GetNumberAsInt();
    const std::string& unreadable = webp_unreadable_reason();
    if (unreadable.empty()) return {source, TextureImageTypes::png_jpeg_webp};
    // A file that requires the extension was refused by check_extensions.
    cx.warn(tname + " EXT_texture_webp: OpenImageIO cannot decode WebP here (" + unreadable + "); " +
            (tex.source == -1 ? "the texture has no fallback source, so the factor is used alone"
                              : "its fallback image " + std::to_string(tex.source) + " is used"));
    return {tex.source, TextureImageTypes::png_jpeg};
}

}  // namespace

std::int32_t GltfContext::texture_index(const tinygltf::TextureInfo& info, bool srgb,
                                        const std::string& what) {
    if (info.index == -1) return -1;
    if (info.index < 0 || static_cast<std::size_t>(info.index) >= model.textures.size())
        fail(what + " refers to texture " + std::to_string(info.index) + ", but the file has " +
             std::to_string(model.textures.size()) + " textures");
    if (!options.load_textures) return -1;
    const auto key = std::make_pair(info.index, srgb);
    if (const auto it = textures_.find(key); it != textures_.end()) return it->second;
    std::int32_t& slot = textures_[key];
    slot = -1;

    const tinygltf::Texture& tex = model.textures[static_cast<std::size_t>(info.index)];
    const std::string tname = "texture " + std::to_string(info.index);
    const TextureSource source = texture_source(*this, tex, tname);
    if (source.image == -1) {
        // A KTX2 texture without a fallback: the extension's one warning says so.
        if (tex.extensions.count("KHR_texture_basisu") == 0 || !lists(model.extensionsUsed, "KHR_texture_basisu"))
            warn(tname + " has no PNG/JPEG source; the factor is used alone");
        return -1;
    }
    if (source.image < 0 || static_cast<std::size_t>(source.image) >= model.images.size())
        fail(tname + " refers to image " + std::to_string(source.image) + ", but the file has " +
             std::to_string(model.images.size()) + " images");
    Wrap wrap_s = Wrap::repeat, wrap_t = Wrap::repeat;
    Filter filter = Filter::linear;
    if (tex.sampler != -1) {
        if (tex.sampler < 0 || static_cast<std::size_t>(tex.sampler) >= model.samplers.size())
            fail(tname + " refers to sampler " + std::to_string(tex.sampler) +
                 ", but the file has " + std::to_string(model.samplers.size()) + " samplers");
        const tinygltf::Sampler& smp = model.samplers[static_cast<std::size_t>(tex.sampler)];
        const std::string sname = "sampler " + std::to_string(tex.sampler);
        wrap_s = wrap_mode(smp.wrapS, sname);
        wrap_t = wrap_mode(smp.wrapT, sname);
        if (smp.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST)
            filter = Filter::nearest;
        else if (smp.magFilter != -1 && smp.magFilter != TINYGLTF_TEXTURE_FILTER_LINEAR)
            fail(sname + ": magFilter " + std::to_string(smp.magFilter) +
                 " is not NEAREST or LINEAR");
    }
    const auto decoded_key = std::make_tuple(source.image, srgb, static_cast<int>(wrap_s),
                                             static_cast<int>(wrap_t), static_cast<int>(filter));
    if (const auto it = decoded_.find(decoded_key); it != decoded_.end()) return slot = it->second;
    decoded_[decoded_key] = -1;  // a failed decode is not retried
    const tinygltf::Image& img = model.images[static_cast<std::size_t>(source.image)];
    const std::string iname = "image " + std::to_string(source.image) +
                              (img.uri.empty() || img.uri.rfind("data:", 0) == 0
                                   ? std::string()
                                   : " ('" + printable(img.uri) + "')");
    std::span<const unsigned char> bytes = img.image;
    if (img.bufferView != -1) bytes = view_bytes(*this, img.bufferView, iname, nullptr);
    if (bytes.empty()) {
        warn(iname + " is missing or empty; the factor is used alone");
        return -1;
    }
    Texture t;
    try {
        t = decode_texture(bytes, srgb, iname, budget, source.types);
    } catch (const MemoryBudgetError&) {
        throw;  // not a bad image: the whole load is over its limit
    } catch (const SceneError& e) {
        warn(std::string(e.what()) + "; the factor is used alone");
        return -1;
    }
    t.wrap_s = wrap_s;
    t.wrap_t = wrap_t;
    t.filter = filter;
    t.name = img.name.empty() ? iname : img.name;
    slot = static_cast<std::int32_t>(scene.textures.size());
    decoded_[decoded_key] = slot;
    scene.textures.push_back(std::move(t));
    return slot;
}

TextureMapping GltfContext::texture_mapping(int tex_coord, const tinygltf::ExtensionMap& extensions,
                                            const std::string& what) {
    if (tex_coord < 0) fail(what + ": texCoord " + std::to_string(tex_coord) + " is negative");
    const auto it = extensions.find("KHR_texture_transform");
    if (it == extensions.end()) {
        TextureMapping m;
        m.uv_set = static_cast<std::uint32_t>(tex_coord);
        return m;
    }
    const tinygltf::Value& ext = it->second;
    const std::string ewhat = what + " KHR_texture_transform";
    // A pair of finite numbers that fit a float (offset, scale), or the default.
    const auto pair = [&](const char* key, double fallback, double out[2]) {
        out[0] = out[1] = fallback;
        if (!ext.IsObject() || !ext.Has(key)) return;
        const tinygltf::Value& v = ext.Get(key);
        if (!v.IsArray() || v.ArrayLen() != 2 || !v.Get(0).IsNumber() || !v.Get(1).IsNumber())
            fail(ewhat + ": " + key + " must be 2 numbers");
        for (int k = 0; k < 2; ++k)
            out[k] =
                static_cast<double>(finite_float(v.Get(k).GetNumberAsDouble(), ewhat + " " + key));
    };
    double offset[2], scale[2];
    pair("offset", 0, offset);
    pair("scale", 1, scale);
    const double rotation = number_or(ext, "rotation", 0, ewhat);
    finite_float(rotation, ewhat + " rotation");
    std::uint32_t set = static_cast<std::uint32_t>(tex_coord);
    if (ext.IsObject() && ext.Has("texCoord")) {
        const tinygltf::Value& t = ext.Get("texCoord");
        if (!t.IsInt() || t.GetNumberAsInt() < 0)
            fail(ewhat + ": texCoord must be a non-negative integer");
        set = static_cast<std::uint32_t>(t.GetNumberAsInt());
    }
    return texture_transform(set, offset[0], offset[1], rotation, scale[0], scale[1]);
}

void GltfContext::load_materials() {
    const auto unit = [&](double x, const std::string& what) {
        if (x < 0 || x > 1) warn(what + " " + std::to_string(x) + " is outside [0, 1]; clamped");
        return static_cast<float>(std::clamp(x, 0.0, 1.0));
    };
    const auto non_negative = [&](double x, const std::string& what) {
        if (x < 0) warn(what + " " + std::to_string(x) + " is negative; clamped to 0");
        return std::max(x, 0.0);
    };
    for (std::size_t i = 0; i < model.materials.size(); ++i) {
        const tinygltf::Material& gm = model.materials[i];
        const tinygltf::PbrMetallicRoughness& pbr = gm.pbrMetallicRoughness;
        const std::string what = "material " + std::to_string(i);
        Material m;
        m.name = gm.name;

        const auto base = factors(pbr.baseColorFactor, {1, 1, 1, 1}, what + " baseColorFactor");
        m.base_color = {unit(base[0], what + " baseColorFactor"),
                        unit(base[1], what + " baseColorFactor"),
                        unit(base[2], what + " baseColorFactor")};
        m.alpha = unit(base[3], what + " baseColorFactor");
        if (!std::isfinite(pbr.metallicFactor) || !std::isfinite(pbr.roughnessFactor))
            fail(what + ": metallicFactor and roughnessFactor must be finite");
        m.metallic = unit(pbr.metallicFactor, what + " metallicFactor");
        m.roughness = unit(pbr.roughnessFactor, what + " roughnessFactor");

        const auto emissive = factors(gm.emissiveFactor, {0, 0, 0}, what + " emissiveFactor");
        double strength = 1;
        if (const auto it = gm.extensions.find("KHR_materials_emissive_strength");
            it != gm.extensions.end())
            strength = non_negative(
                number_or(it->second, "emissiveStrength", 1, what + " KHR_materials_emissive_strength"),
                what + " emissiveStrength");
        // The radiance is factor x strength in float: each must be finite as a float, and so
        // must their product (1e38 x 17 overflows), or the light would turn into inf or NaN
        // samples and the image black.
        const float strength_f = finite_float(strength, what + " emissiveStrength");
        float radiance[3];
        for (int k = 0; k < 3; ++k) {
            const float f = finite_float(non_negative(emissive[k], what + " emissiveFactor"),
                                         what + " emissiveFactor");
            radiance[k] = f * strength_f;
            if (!std::isfinite(radiance[k]))
                fail(what + ": emissiveFactor x emissiveStrength (" +
                     number_text(static_cast<double>(f)) + " x " +
                     number_text(static_cast<double>(strength_f)) + ") overflows float");
        }
        m.emissive = {radiance[0], radiance[1], radiance[2]};

        if (const auto it = gm.extensions.find("KHR_materials_specular");
            it != gm.extensions.end()) {
            const tinygltf::Value& ext = it->second;
            const std::string ewhat = what + " KHR_materials_specular";
            m.specular = unit(number_or(ext, "specularFactor", 1, ewhat), ewhat + " specularFactor");
            if (ext.IsObject() && ext.Has("specularColorFactor")) {
                const tinygltf::Value& c = ext.Get("specularColorFactor");
                if (!c.IsArray() || c.ArrayLen() != 3)
                    fail(ewhat + ": specularColorFactor must be 3 numbers");
                float rgb[3];
                for (int k = 0; k < 3; ++k) {
                    if (!c.Get(k).IsNumber() || !std::isfinite(c.Get(k).GetNumberAsDouble()))
                        fail(ewhat + ": specularColorFactor must be 3 finite numbers");
                    rgb[k] = finite_float(non_negative(c.Get(k).GetNumberAsDouble(),
                                                       ewhat + " specularColorFactor"),
                                          ewhat + " specularColorFactor");
                }
                m.specular_color = {rgb[0], rgb[1], rgb[2]};
            }
            if (ext.IsObject() && (ext.Has("specularTexture") || ext.Has("specularColorTexture")))
                warn(ewhat + ": specular textures are not supported; the factors are used alone");
        }

        m.double_sided = gm.doubleSided;
        if (gm.alphaMode == "MASK") {
            m.alpha_mode = AlphaMode::mask;
        } else if (gm.alphaMode == "BLEND") {
            m.alpha_mode = AlphaMode::blend;  // stochastic transparency (render/alpha_blend.h)
        } else if (gm.alphaMode != "OPAQUE") {
            fail(what + ": alphaMode '" + gm.alphaMode + "' is not OPAQUE, MASK or BLEND");
        }
        if (!std::isfinite(gm.alphaCutoff) || gm.alphaCutoff < 0)
            fail(what + ": alphaCutoff must be a finite number >= 0");
        m.alpha_cutoff = static_cast<float>(gm.alphaCutoff);
        // occlusionTexture is ignored without a warning: a path tracer computes occlusion.

        m.base_color_texture =
            mapped_texture_index(pbr.baseColorTexture, true, what + " baseColorTexture", m.base_color_mapping);
        m.metallic_roughness_texture = mapped_texture_index(
            pbr.metallicRoughnessTexture, false, what + " metallicRoughnessTexture", m.metallic_roughness_mapping);
        m.emissive_texture =
            mapped_texture_index(gm.emissiveTexture, true, what + " emissiveTexture", m.emissive_mapping);
        load_normal_texture(gm, m, what);
        load_transmission_extensions(gm, m, what);
        load_layer_extensions(gm, m, what);
        scene_uv_sets |= uv_sets_of(m);
        scene.materials.push_back(std::move(m));
    }
}

std::uint32_t GltfContext::material_index(int gltf_material, const std::string& what) {
    if (gltf_material == -1) {
        default_material_used_ = true;
        return static_cast<std::uint32_t>(model.materials.size());
    }
    if (gltf_material < 0 || static_cast<std::size_t>(gltf_material) >= model.materials.size())
        fail(what + " refers to material " + std::to_string(gltf_material) +
             ", but the file has " + std::to_string(model.materials.size()) + " materials");
    return static_cast<std::uint32_t>(gltf_material);
}

// The texture's uv set and transform first (checked even when textures are not loaded),
// then the texture itself unless it names a set beyond kMaxUvSets.
std::int32_t GltfContext::mapped_texture_index(const tinygltf::TextureInfo& info, bool srgb, const std::string& what,
                                               TextureMapping& mapping) {
    mapping = texture_mapping(info.texCoord, info.extensions, what);
    const std::int32_t t = texture_index(info, srgb, what);
    if (t >= 0 && mapping.uv_set >= kMaxUvSets) {
        warn(what + " uses TEXCOORD_" + std::to_string(mapping.uv_set) + "; tripla reads TEXCOORD_0 to " +
             std::to_string(kMaxUvSets - 1) + ", so the factor is used alone");
        mapping = {};
        return -1;
    }
    return t;
}

bool GltfContext::material_needs_uv(std::uint32_t material) const {
    return (material_uv_sets(material) & 1u) != 0;
}

std::uint32_t GltfContext::material_uv_sets(std::uint32_t material) const {
    if (material >= scene.materials.size()) return 0;
    return uv_sets_of(scene.materials[material]);
}

bool GltfContext::material_needs_tangents(std::uint32_t material) const {
    return material < scene.materials.size() &&
           (scene.materials[material].normal_texture >= 0 || scene.materials[material].clearcoat_normal_texture >= 0);
}

void GltfContext::finish() {
    if (default_material_used_) {
        Material m;  // glTF 2.0 spec 3.9.6: all factors at their defaults, no textures
        m.name = "default";
        scene.materials.push_back(m);
    }
    bool any_texture = false;
    for (std::uint32_t i = 0; i < scene.materials.size(); ++i)
        any_texture = any_texture || material_needs_uv(i);
    if (!any_texture) scene.vertex_uv.clear();
    for (auto& set : scene.extra_uv_sets) set.shrink_to_fit();
    scene.vertex_color.shrink_to_fit();
    // Tangents were stored for every vertex once a normal-mapped material existed; keep
    // them only if a triangle uses one ("model only what a scene needs").
    bool any_normal_map = false;
    for (const std::uint32_t m : scene.triangle_material)
        if (material_needs_tangents(m)) {
            any_normal_map = true;
            break;
        }
    if (!any_normal_map) scene.vertex_tangent.clear();
    scene.vertex_tangent.shrink_to_fit();
    // The arrays grew by doubling; the scene lives for the whole render, so return the slack
    // (up to half of each array: 104 -> 77 MiB for the 871k-triangle Stanford dragon).
    scene.triangles.shrink_to_fit();
    scene.triangle_material.shrink_to_fit();
    scene.raysmd_prim_id.shrink_to_fit();
    scene.triangle_vertices.shrink_to_fit();
    scene.vertex_normal.shrink_to_fit();
    scene.vertex_uv.shrink_to_fit();
    scene.emissive_triangles.shrink_to_fit();
}

}  // namespace tripla::detail
