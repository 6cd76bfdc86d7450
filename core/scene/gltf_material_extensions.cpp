// The material fields for normal maps, glass and layers: normalTexture (glTF 2.0 sec. 3.9.3),
// KHR_materials_transmission, KHR_materials_ior, KHR_materials_volume, KHR_materials_clearcoat
// and KHR_materials_sheen. Types were checked
// by gltf_json_check.cpp; here out-of-range values are clamped with a warning and values
// that do not fit a float are errors, like the other material fields (gltf_materials.cpp).
#include <algorithm>
#include <string>

#include "scene/gltf_context.h"
#include "scene/material.h"

namespace tripla::detail {

namespace {

// A textureInfo object inside an extension (tinygltf parses only the core ones): index
// and texCoord, with the extensions kept so a texture transform still applies.
tinygltf::TextureInfo texture_info_of(const tinygltf::Value& v) {
    tinygltf::TextureInfo t;
    if (v.Has("index")) t.index = v.Get("index").GetNumberAsInt();
    if (v.Has("texCoord")) t.texCoord = v.Get("texCoord").GetNumberAsInt();
    if (v.Has("extensions") && v.Get("extensions").IsObject()) {
        const tinygltf::Value& e = v.Get("extensions");
        for (const std::string& k : e.Keys()) t.extensions[k] = e.Get(k);
    }
    return t;
}

}  // namespace

void GltfContext::load_normal_texture(const tinygltf::Material& gm, Material& m,
                                      const std::string& what) {
    const tinygltf::NormalTextureInfo& n = gm.normalTexture;
    if (n.index == -1) return;
    m.normal_scale = finite_float(n.scale, what + " normalTexture.scale");
    tinygltf::TextureInfo info;
    info.index = n.index;
    info.texCoord = n.texCoord;
    info.extensions = n.extensions;
    // Linear: a normal map holds vectors, not colours (glTF 2.0 sec. 3.9.3). Its uv set and
    // transform also give the tangent frame (gltf_tangents.cpp).
    m.normal_texture = mapped_texture_index(info, false, what + " normalTexture", m.normal_mapping);
    if (m.normal_texture >= 0) scene_needs_tangents = true;
}

void GltfContext::load_transmission_extensions(const tinygltf::Material& gm, Material& m,
                                               const std::string& what) {
    const auto unit = [&](double x, const std::string& field) {
        if (x < 0 || x > 1) warn(field + " " + number_text(x) + " is outside [0, 1]; clamped");
        return static_cast<float>(std::clamp(x, 0.0, 1.0));
    };
    if (const auto it = gm.extensions.find("KHR_materials_transmission"); it != gm.extensions.end()) {
        const tinygltf::Value& ext = it->second;
        const std::string ewhat = what + " KHR_materials_transmission";
        m.transmission = unit(number_or(ext, "transmissionFactor", 0, ewhat), ewhat + " transmissionFactor");
        if (ext.IsObject() && ext.Has("transmissionTexture")) {
            const int tex = mapped_texture_index(texture_info_of(ext.Get("transmissionTexture")), false,
                                                 ewhat + " transmissionTexture", m.transmission_mapping);
            // The texture's R channel multiplies the factor: with factor 0 it adds nothing.
            if (m.transmission > 0) m.transmission_texture = tex;
        }
    }
    if (const auto it = gm.extensions.find("KHR_materials_ior"); it != gm.extensions.end()) {
        const std::string ewhat = what + " KHR_materials_ior";
        const double ior = number_or(it->second, "ior", 1.5, ewhat);
        if (ior < 1) warn(ewhat + ": ior " + number_text(ior) + " is below 1; clamped to 1");
        m.ior = finite_float(std::max(ior, 1.0), ewhat + " ior");
        m.dielectric_f0 = dielectric_f0_from_ior(m.ior);
    }
    if (const auto it = gm.extensions.find("KHR_materials_volume"); it != gm.extensions.end()) {
        const tinygltf::Value& ext = it->second;
        const std::string ewhat = what + " KHR_materials_volume";
        const double thickness = number_or(ext, "thicknessFactor", 0, ewhat);
        if (thickness < 0) warn(ewhat + ": thicknessFactor " + number_text(thickness) + " is negative; clamped to 0");
        m.thickness = finite_float(std::max(thickness, 0.0), ewhat + " thicknessFactor");
        // A path tracer measures the thickness along each ray; the factor only decides
        // thin-walled (0) or volume (> 0), and the thickness texture is not needed.
        const double distance =
            number_or(ext, "attenuationDistance", static_cast<double>(INFINITY), ewhat);
        if (!(distance > 0)) {
            warn(ewhat + ": attenuationDistance " + number_text(distance) +
                 " is not positive; no attenuation");
        } else {
            m.attenuation_distance = static_cast<float>(distance);  // +inf when absent
            if (!(m.attenuation_distance > 0))
                fail(ewhat + ": attenuationDistance " + number_text(distance) + " rounds to 0 as a float");
        }
        if (ext.IsObject() && ext.Has("attenuationColor")) {
            const tinygltf::Value& c = ext.Get("attenuationColor");
            if (!c.IsArray() || c.ArrayLen() != 3) fail(ewhat + ": attenuationColor must be 3 numbers");
            float rgb[3];
            for (int k = 0; k < 3; ++k) {
                if (!c.Get(k).IsNumber() || !std::isfinite(c.Get(k).GetNumberAsDouble()))
                    fail(ewhat + ": attenuationColor must be 3 finite numbers");
                rgb[k] = unit(c.Get(k).GetNumberAsDouble(), ewhat + " attenuationColor");
            }
            m.attenuation_color = {rgb[0], rgb[1], rgb[2]};
        }
    }
}

void GltfContext::load_layer_extensions(const tinygltf::Material& gm, Material& m, const std::string& what) {
    const auto unit = [&](double x, const std::string& field) {
        if (x < 0 || x > 1) warn(field + " " + number_text(x) + " is outside [0, 1]; clamped");
        return static_cast<float>(std::clamp(x, 0.0, 1.0));
    };
    // A texture of a layer: read only when its factor can make it count (a factor of 0
    // disables the layer, and the texture only multiplies the factor), but its uv set and
    // transform are checked either way.
    const auto layer_texture = [&](const tinygltf::Value& ext, const char* key, bool srgb, const std::string& ewhat,
                                   TextureMapping& mapping, bool used) -> std::int32_t {
        if (!ext.IsObject() || !ext.Has(key)) return -1;
        const tinygltf::TextureInfo info = texture_info_of(ext.Get(key));
        if (used) return mapped_texture_index(info, srgb, ewhat + " " + key, mapping);
        mapping = texture_mapping(info.texCoord, info.extensions, ewhat + " " + key);
        return -1;
    };
    if (const auto it = gm.extensions.find("KHR_materials_clearcoat"); it != gm.extensions.end()) {
        const tinygltf::Value& ext = it->second;
        const std::string ewhat = what + " KHR_materials_clearcoat";
        m.clearcoat = unit(number_or(ext, "clearcoatFactor", 0, ewhat), ewhat + " clearcoatFactor");
        m.clearcoat_roughness =
            unit(number_or(ext, "clearcoatRoughnessFactor", 0, ewhat), ewhat + " clearcoatRoughnessFactor");
        const bool on = m.clearcoat > 0;
        // All three are linear (the extension: "All clearcoat textures contain RGB components
        // in linear space").
        m.clearcoat_texture = layer_texture(ext, "clearcoatTexture", false, ewhat, m.clearcoat_mapping, on);
        m.clearcoat_roughness_texture = layer_texture(ext, "clearcoatRoughnessTexture", false, ewhat,
                                                      m.clearcoat_roughness_mapping, on && m.clearcoat_roughness > 0);
        if (ext.IsObject() && ext.Has("clearcoatNormalTexture")) {
            const tinygltf::Value& n = ext.Get("clearcoatNormalTexture");
            const std::string nwhat = ewhat + " clearcoatNormalTexture";
            if (n.IsObject() && n.Has("scale")) {
                if (!n.Get("scale").IsNumber()) fail(nwhat + ": scale must be a number");
                m.clearcoat_normal_scale = finite_float(n.Get("scale").GetNumberAsDouble(), nwhat + ".scale");
            }
            const tinygltf::TextureInfo info = texture_info_of(n);
            if (on) {
                m.clearcoat_normal_texture = mapped_texture_index(info, false, nwhat, m.clearcoat_normal_mapping);
            } else {
                m.clearcoat_normal_mapping = texture_mapping(info.texCoord, info.extensions, nwhat);
            }
            if (m.clearcoat_normal_texture >= 0) scene_needs_tangents = true;
        }
    }
    if (const auto it = gm.extensions.find("KHR_materials_sheen"); it != gm.extensions.end()) {
        const tinygltf::Value& ext = it->second;
        const std::string ewhat = what + " KHR_materials_sheen";
        if (ext.IsObject() && ext.Has("sheenColorFactor")) {
            const tinygltf::Value& c = ext.Get("sheenColorFactor");
            if (!c.IsArray() || c.ArrayLen() != 3) fail(ewhat + ": sheenColorFactor must be 3 numbers");
            float rgb[3];
            for (int k = 0; k < 3; ++k) {
                if (!c.Get(k).IsNumber() || !std::isfinite(c.Get(k).GetNumberAsDouble()))
                    fail(ewhat + ": sheenColorFactor must be 3 finite numbers");
                rgb[k] = unit(c.Get(k).GetNumberAsDouble(), ewhat + " sheenColorFactor");
            }
            m.sheen_color = {rgb[0], rgb[1], rgb[2]};
        }
        m.sheen_roughness = unit(number_or(ext, "sheenRoughnessFactor", 0, ewhat), ewhat + " sheenRoughnessFactor");
        const bool on = m.has_sheen();
        // The colour is sRGB-encoded, the roughness (alpha channel) linear.
        m.sheen_color_texture = layer_texture(ext, "sheenColorTexture", true, ewhat, m.sheen_color_mapping, on);
        m.sheen_roughness_texture =
            layer_texture(ext, "sheenRoughnessTexture", false, ewhat, m.sheen_roughness_mapping, on && m.sheen_roughness > 0);
    }
}

}  // namespace tripla::detail
