#include "scene/gltf_json_check.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>
#include <tiny_gltf.h>

#include "io/scene_error.h"

namespace tripla::detail {

namespace {

using nlohmann::json;

// Peak bytes per parsed value while tinygltf loads the document, measured with tripla --info
// on the Cornell box with N values of one kind in an array in the root's `extras` (peak RSS
// from /usr/bin/time -v, minus that of the Cornell box alone and the file's size, divided by
// N; g++ 12, glibc 2.36, nlohmann-json 3.11.2, tinygltf 2.7 on Debian 12, 2-core AMD EPYC
// guest). N = 10^6: a number 215-217 B (0 or 0.5), the string "a" 261 B and a 32-character
// one 388 B (4.1 B per character; 3.0 for 10^3 strings of 10^4), a member "k123456": 0 in one
// object 373 B. N = 5 x 10^5: [0] 434 B, [0,1] 610 B, [[[[0]]]] 1105 B, {"a":0} 593 B,
// {"a":0,"b":1} 913 B, {"name":"node"} 642 B: a non-empty array about 180-220 B, an object
// about 270 B, a member in a small object about 105-160 B. That is nlohmann::json's node and
// its container's slot (16 B each, vectors grown by doubling), tinygltf's tinygltf::Value of
// it (152 B) and their heap blocks: the two trees are alive together while tinygltf converts
// `extras`. Rounded up, with 5 B per character of strings and keys. Mixed documents peaked at
// 0.80-0.85 of the estimated load (file included; {"a":[0,"x"],"bb":{"c":true}} x 3 x 10^5,
// [[0.25,1],[2,3]] x 3 x 10^5, 3 x 10^5 members with 22-character keys and 34-character values).
constexpr std::uint64_t kScalarBytes = 224;
constexpr std::uint64_t kStringBytes = 264;
constexpr std::uint64_t kMemberBytes = 160;
constexpr std::uint64_t kContainerBytes = 288;
constexpr std::uint64_t kBytesPerCharacter = 5;
// tinygltf appends each array's structs to its model's vectors (emplace_back): at most twice
// the final size is resident, when a vector moves into its doubled block.
constexpr std::uint64_t kVectorGrowth = 2;

enum class Kind { integer, number, string, boolean, object, array };

const char* kind_name(Kind k) {
    switch (k) {
        case Kind::integer:
            return "a non-negative integer";
        case Kind::number:
            return "a number";
        case Kind::string:
            return "a string";
        case Kind::boolean:
            return "a boolean";
        case Kind::object:
            return "an object";
        case Kind::array:
            return "an array";
    }
    return "?";
}

bool is_kind(const json& v, Kind k) {
    switch (k) {
        case Kind::integer:
            // Every integer of the glTF 2.0 schema (ids, counts, offsets, enums) has minimum
            // 0. Integral floats (1.0) are accepted: some exporters write every number as a
            // float, and the value is unambiguous.
            if (v.is_number_unsigned()) return true;
            if (v.is_number_integer()) return v.get<std::int64_t>() >= 0;
            return v.is_number_float() && v.get<double>() >= 0 &&
                   std::floor(v.get<double>()) == v.get<double>();
        case Kind::number:
            return v.is_number();
        case Kind::string:
            return v.is_string();
        case Kind::boolean:
            return v.is_boolean();
        case Kind::object:
            return v.is_object();
        case Kind::array:
            return v.is_array();
    }
    return false;
}

[[noreturn]] void wrong(const std::string& path, const std::string& expected) {
    throw SceneError("wrong type: " + path + " must be " + expected);
}

// The member `key` of object o if present (o is known to be an object).
const json* member(const json& o, const char* key) {
    const auto it = o.find(key);
    return it == o.end() ? nullptr : &*it;
}

void opt(const json& o, const char* key, Kind k, const std::string& path) {
    if (const json* v = member(o, key); v && !is_kind(*v, k)) wrong(path + "." + key, kind_name(k));
}

// An optional array of `k`, of exactly `len` elements when len > 0.
void opt_array(const json& o, const char* key, Kind k, std::size_t len, const std::string& path) {
    const json* v = member(o, key);
    if (!v) return;
    const std::string p = path + "." + key;
    const std::string expected = "an array of " + (len ? std::to_string(len) + " " : std::string()) +
                                 (k == Kind::integer ? "integers"
                                  : k == Kind::number ? "numbers"
                                  : k == Kind::string ? "strings"
                                                      : "objects");
    if (!v->is_array() || (len && v->size() != len)) wrong(p, expected);
    for (const json& e : *v)
        if (!is_kind(e, k)) wrong(p, expected);
}

// Checks what every glTF object may carry: a string name and an object of object extensions.
void common(const json& o, const std::string& path) {
    opt(o, "name", Kind::string, path);
    if (const json* ext = member(o, "extensions")) {
        if (!ext->is_object()) wrong(path + ".extensions", "an object");
        for (const auto& [k, v] : ext->items())
            if (!v.is_object()) wrong(path + ".extensions." + k, "an object");
    }
}

// An optional object member; calls check(object, path) when present.
template <class F>
void opt_object(const json& o, const char* key, const std::string& path, F check) {
    const json* v = member(o, key);
    if (!v) return;
    const std::string p = path + "." + key;
    if (!v->is_object()) wrong(p, "an object");
    common(*v, p);
    check(*v, p);
}

// An optional array of objects; calls check(element, path) for each.
template <class F>
void opt_objects(const json& o, const char* key, const std::string& path, F check) {
    const json* v = member(o, key);
    if (!v) return;
    const std::string p = path.empty() ? key : path + "." + key;
    if (!v->is_array()) wrong(p, "an array of objects");
    for (std::size_t i = 0; i < v->size(); ++i) {
        const std::string pi = p + "[" + std::to_string(i) + "]";
        if (!(*v)[i].is_object()) wrong(pi, "an object");
        common((*v)[i], pi);
        check((*v)[i], pi);
    }
}

void texture_info(const json& t, const std::string& p) {
    opt(t, "index", Kind::integer, p);
    opt(t, "texCoord", Kind::integer, p);
    opt(t, "scale", Kind::number, p);
    opt(t, "strength", Kind::number, p);
    if (const json* ext = member(t, "extensions"))
        opt_object(*ext, "KHR_texture_transform", p + ".extensions", [](const json& x, const std::string& xp) {
            opt_array(x, "offset", Kind::number, 2, xp);
            opt(x, "rotation", Kind::number, xp);
            opt_array(x, "scale", Kind::number, 2, xp);
            opt(x, "texCoord", Kind::integer, xp);
        });
}

void check_material(const json& m, const std::string& p) {
    opt_object(m, "pbrMetallicRoughness", p, [](const json& r, const std::string& rp) {
        opt_array(r, "baseColorFactor", Kind::number, 4, rp);
        opt(r, "metallicFactor", Kind::number, rp);
        opt(r, "roughnessFactor", Kind::number, rp);
        opt_object(r, "baseColorTexture", rp, texture_info);
        opt_object(r, "metallicRoughnessTexture", rp, texture_info);
    });
    opt_object(m, "normalTexture", p, texture_info);
    opt_object(m, "occlusionTexture", p, texture_info);
    opt_object(m, "emissiveTexture", p, texture_info);
    opt_array(m, "emissiveFactor", Kind::number, 3, p);
    opt(m, "alphaMode", Kind::string, p);
    opt(m, "alphaCutoff", Kind::number, p);
    opt(m, "doubleSided", Kind::boolean, p);
    if (const json* ext = member(m, "extensions")) {
        const std::string ep = p + ".extensions";
        opt_object(*ext, "KHR_materials_emissive_strength", ep,
                   [](const json& e, const std::string& pp) {
                       opt(e, "emissiveStrength", Kind::number, pp);
                   });
        opt_object(*ext, "KHR_materials_specular", ep, [](const json& e, const std::string& pp) {
            opt(e, "specularFactor", Kind::number, pp);
            opt_array(e, "specularColorFactor", Kind::number, 3, pp);
            opt_object(e, "specularTexture", pp, texture_info);
            opt_object(e, "specularColorTexture", pp, texture_info);
        });
        opt_object(*ext, "KHR_materials_transmission", ep, [](const json& e, const std::string& pp) {
            opt(e, "transmissionFactor", Kind::number, pp);
            opt_object(e, "transmissionTexture", pp, texture_info);
        });
        opt_object(*ext, "KHR_materials_ior", ep, [](const json& e, const std::string& pp) {
            opt(e, "ior", Kind::number, pp);
        });
        opt_object(*ext, "KHR_materials_volume", ep, [](const json& e, const std::string& pp) {
            opt(e, "thicknessFactor", Kind::number, pp);
            opt_object(e, "thicknessTexture", pp, texture_info);
            opt(e, "attenuationDistance", Kind::number, pp);
            opt_array(e, "attenuationColor", Kind::number, 3, pp);
        });
    }
}

// Throws when arrays and objects nest deeper than kMaxJsonDepth. Brackets inside strings
// do not count; the scan ignores everything else, so invalid JSON is left to the parser.
// Counts what the parsed document will hold (JsonCounts), for its memory estimate.
JsonCounts scan_json(std::span<const unsigned char> text) {
    JsonCounts n;
    int depth = 0;
    bool in_string = false, escaped = false;
    // A string just closed: a key when a ':' follows, else a value.
    bool string_closed = false;
    std::uint64_t string_bytes = 0;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const unsigned char c = text[i];
        if (in_string) {
            if (escaped) escaped = false;
            else if (c == '\\') escaped = true;
            else if (c == '"') in_string = false, string_closed = true;
            else ++string_bytes;
            continue;
        }
        if (c == ' ' || c == '\t' || c == '\n' || c == '\r') continue;
        if (string_closed) {
            string_closed = false;
            if (c == ':') {
                ++n.members;
                n.key_bytes += string_bytes;
            } else {
                ++n.strings;
                n.string_bytes += string_bytes;
            }
        }
        if (c == '"') {
            in_string = true;
            string_bytes = 0;
        } else if (c == '[' || c == '{') {
            ++n.containers;
            if (++depth > kMaxJsonDepth)
                throw SceneError("JSON nests arrays/objects deeper than " +
                                 std::to_string(kMaxJsonDepth) + " levels (at byte " +
                                 std::to_string(i) + "); refused before parsing");
        } else if (c == ']' || c == '}') {
            --depth;
        } else if (c != ',' && c != ':') {
            // The first character of a number, true, false or null.
            const unsigned char before = i > 0 ? text[i - 1] : ',';
            if (!(before == '-' || before == '+' || before == '.' || (before >= '0' && before <= '9') ||
                  (before >= 'a' && before <= 'z') || (before >= 'A' && before <= 'Z')))
                ++n.scalars;
        }
    }
    if (string_closed) {
        ++n.strings;
        n.string_bytes += string_bytes;
    }
    return n;
}

// An external URI must be relative to the .gltf (tinygltf would join an absolute one onto
// the base directory and report "File not found").
void check_uri(const json& o, const std::string& path) {
    const json* uri = member(o, "uri");
    if (!uri || !uri->is_string()) return;
    const std::string u = uri->get<std::string>();
    if (u.rfind("data:", 0) == 0) return;
    if (!u.empty() && (u[0] == '/' || u[0] == '\\' || u.rfind("file:", 0) == 0))
        throw SceneError(path + ".uri '" + u.substr(0, 60) +
                         "': absolute paths are refused; give a path relative to the .gltf");
}

void check_document(const json& d) {
    if (!d.is_object()) throw SceneError("wrong type: the glTF document must be a JSON object");
    common(d, "root");
    opt(d, "asset", Kind::object, "root");
    if (const json* a = member(d, "asset")) {
        opt(*a, "version", Kind::string, "asset");
        opt(*a, "minVersion", Kind::string, "asset");
        if (const json* v = member(*a, "version"); v && v->get<std::string>().rfind("2.", 0) != 0)
            throw SceneError("asset.version '" + v->get<std::string>().substr(0, 20) +
                             "': tripla reads glTF 2.x only");
    }
    opt(d, "scene", Kind::integer, "root");
    opt_array(d, "extensionsUsed", Kind::string, 0, "root");
    opt_array(d, "extensionsRequired", Kind::string, 0, "root");
    const std::string root;
    opt_objects(d, "scenes", root, [](const json& s, const std::string& p) {
        opt_array(s, "nodes", Kind::integer, 0, p);
    });
    opt_objects(d, "nodes", root, [](const json& n, const std::string& p) {
        opt(n, "camera", Kind::integer, p);
        opt(n, "mesh", Kind::integer, p);
        opt(n, "skin", Kind::integer, p);
        opt_array(n, "children", Kind::integer, 0, p);
        opt_array(n, "matrix", Kind::number, 16, p);
        opt_array(n, "rotation", Kind::number, 4, p);
        opt_array(n, "scale", Kind::number, 3, p);
        opt_array(n, "translation", Kind::number, 3, p);
        opt_array(n, "weights", Kind::number, 0, p);
        if (const json* ext = member(n, "extensions"))
            opt_object(*ext, "KHR_lights_punctual", p + ".extensions",
                       [](const json& l, const std::string& lp) {
                           opt(l, "light", Kind::integer, lp);
                       });
    });
    opt_objects(d, "meshes", root, [](const json& m, const std::string& p) {
        opt_array(m, "weights", Kind::number, 0, p);
        opt_objects(m, "primitives", p, [](const json& pr, const std::string& pp) {
            opt(pr, "attributes", Kind::object, pp);
            if (const json* a = member(pr, "attributes"))
                for (const auto& [k, v] : a->items())
                    if (!is_kind(v, Kind::integer)) wrong(pp + ".attributes." + k, kind_name(Kind::integer));
            opt(pr, "indices", Kind::integer, pp);
            opt(pr, "material", Kind::integer, pp);
            opt(pr, "mode", Kind::integer, pp);
            opt_array(pr, "targets", Kind::object, 0, pp);
        });
    });
    opt_objects(d, "accessors", root, [](const json& a, const std::string& p) {
        opt(a, "bufferView", Kind::integer, p);
        opt(a, "byteOffset", Kind::integer, p);
        opt(a, "componentType", Kind::integer, p);
        opt(a, "normalized", Kind::boolean, p);
        opt(a, "count", Kind::integer, p);
        opt(a, "type", Kind::string, p);
        opt_array(a, "min", Kind::number, 0, p);
        opt_array(a, "max", Kind::number, 0, p);
        opt_object(a, "sparse", p, [](const json& s, const std::string& sp) {
            opt(s, "count", Kind::integer, sp);
            // tinygltf stores the count in an int: 2^31 would wrap to a negative number.
            if (const json* c = member(s, "count");
                c && (c->get<double>() < 1 || c->get<double>() > 2147483647.0))
                throw SceneError(sp + ".count " + c->dump() + " is outside [1, 2147483647]");
            opt_object(s, "indices", sp, [](const json& i, const std::string& ip) {
                opt(i, "bufferView", Kind::integer, ip);
                opt(i, "byteOffset", Kind::integer, ip);
                opt(i, "componentType", Kind::integer, ip);
            });
            opt_object(s, "values", sp, [](const json& v, const std::string& vp) {
                opt(v, "bufferView", Kind::integer, vp);
                opt(v, "byteOffset", Kind::integer, vp);
            });
        });
    });
    opt_objects(d, "bufferViews", root, [](const json& v, const std::string& p) {
        opt(v, "buffer", Kind::integer, p);
        opt(v, "byteOffset", Kind::integer, p);
        opt(v, "byteLength", Kind::integer, p);
        opt(v, "byteStride", Kind::integer, p);
        opt(v, "target", Kind::integer, p);
    });
    opt_objects(d, "buffers", root, [](const json& b, const std::string& p) {
        opt(b, "uri", Kind::string, p);
        check_uri(b, p);
        opt(b, "byteLength", Kind::integer, p);
    });
    opt_objects(d, "materials", root, check_material);
    opt_objects(d, "textures", root, [](const json& t, const std::string& p) {
        opt(t, "sampler", Kind::integer, p);
        opt(t, "source", Kind::integer, p);
    });
    opt_objects(d, "images", root, [](const json& i, const std::string& p) {
        opt(i, "uri", Kind::string, p);
        check_uri(i, p);
        opt(i, "mimeType", Kind::string, p);
        opt(i, "bufferView", Kind::integer, p);
    });
    opt_objects(d, "samplers", root, [](const json& s, const std::string& p) {
        for (const char* k : {"magFilter", "minFilter", "wrapS", "wrapT"}) opt(s, k, Kind::integer, p);
    });
    opt_objects(d, "cameras", root, [](const json& c, const std::string& p) {
        opt(c, "type", Kind::string, p);
        const auto numbers = [](const json& o, const std::string& op) {
            for (const char* k : {"aspectRatio", "yfov", "zfar", "znear", "xmag", "ymag"})
                opt(o, k, Kind::number, op);
            // glTF 2.0 schema: aspectRatio exclusiveMinimum 0. tinygltf reads an absent one
            // as 0, so only the JSON can tell a given 0 from none.
            if (const json* r = member(o, "aspectRatio"); r && !(r->get<double>() > 0))
                throw SceneError(op + ".aspectRatio " + r->dump() + " must be > 0");
        };
        opt_object(c, "perspective", p, numbers);
        opt_object(c, "orthographic", p, numbers);
    });
    if (const json* ext = member(d, "extensions"))
        opt_object(*ext, "KHR_lights_punctual", "extensions", [](const json& e, const std::string& p) {
            opt_objects(e, "lights", p, [](const json& l, const std::string& lp) {
                opt(l, "type", Kind::string, lp);
                opt_array(l, "color", Kind::number, 3, lp);
                opt(l, "intensity", Kind::number, lp);
                opt(l, "range", Kind::number, lp);
                opt_object(l, "spot", lp, [](const json& s, const std::string& sp) {
                    opt(s, "innerConeAngle", Kind::number, sp);
                    opt(s, "outerConeAngle", Kind::number, sp);
                });
            });
        });
}

// tinygltf's structs for the document's arrays, without what their members hold (counted in
// the document's bytes); fails naming the array that crosses the budget.
void reserve_model(const json& doc, MemoryBudget& budget) {
    const auto count = [&](const char* key) -> std::uint64_t {
        const json* v = member(doc, key);
        return v && v->is_array() ? v->size() : 0;
    };
    std::uint64_t primitives = 0;
    if (const json* meshes = member(doc, "meshes"); meshes && meshes->is_array())
        for (const json& m : *meshes)
            if (const json* p = m.is_object() ? member(m, "primitives") : nullptr; p && p->is_array())
                primitives += p->size();
    struct Array {
        const char* name;
        std::uint64_t count;
        std::size_t struct_bytes;
    };
    const Array arrays[] = {
        {"nodes", count("nodes"), sizeof(tinygltf::Node)},
        {"meshes", count("meshes"), sizeof(tinygltf::Mesh)},
        {"mesh primitives", primitives, sizeof(tinygltf::Primitive)},
        {"accessors", count("accessors"), sizeof(tinygltf::Accessor)},
        {"bufferViews", count("bufferViews"), sizeof(tinygltf::BufferView)},
        {"buffers", count("buffers"), sizeof(tinygltf::Buffer)},
        {"materials", count("materials"), sizeof(tinygltf::Material)},
        {"textures", count("textures"), sizeof(tinygltf::Texture)},
        {"images", count("images"), sizeof(tinygltf::Image)},
        {"samplers", count("samplers"), sizeof(tinygltf::Sampler)},
        {"cameras", count("cameras"), sizeof(tinygltf::Camera)},
        {"scenes", count("scenes"), sizeof(tinygltf::Scene)},
        {"skins", count("skins"), sizeof(tinygltf::Skin)},
        {"animations", count("animations"), sizeof(tinygltf::Animation)},
    };
    for (const Array& a : arrays)
        if (a.count > 0)
            budget.reserve(a.count * a.struct_bytes * kVectorGrowth,
                           "tinygltf's " + std::to_string(a.count) + " " + a.name + " (" +
                               std::to_string(a.struct_bytes) + " B each)");
}

}  // namespace

std::uint64_t json_document_bytes(const JsonCounts& n) noexcept {
    const auto add = [](std::uint64_t a, std::uint64_t b) {
        std::uint64_t r = 0;
        return __builtin_add_overflow(a, b, &r) ? ~std::uint64_t{0} : r;
    };
    const auto mul = [](std::uint64_t a, std::uint64_t b) {
        std::uint64_t r = 0;
        return __builtin_mul_overflow(a, b, &r) ? ~std::uint64_t{0} : r;
    };
    std::uint64_t b = mul(n.scalars, kScalarBytes);
    b = add(b, mul(n.strings, kStringBytes));
    b = add(b, mul(n.members, kMemberBytes));
    b = add(b, mul(n.containers, kContainerBytes));
    return add(b, mul(add(n.string_bytes, n.key_bytes), kBytesPerCharacter));
}

void check_gltf_json(std::span<const unsigned char> bytes, MemoryBudget& budget) {
    std::span<const unsigned char> text = bytes;
    if (bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0) {
        if (bytes.size() >= 8) {
            std::uint32_t version = 0;
            std::memcpy(&version, bytes.data() + 4, 4);
            // GLB header: magic, version, length; glTF 2.0 spec 4.4.2: version must be 2.
            if (version != 2)
                throw SceneError("GLB version " + std::to_string(version) +
                                 ": glTF 2.0 requires GLB version 2");
        }
        // GLB: 12-byte header, then chunk 0 = (length, type 'JSON', data). A header too short
        // to hold it is reported by tinygltf.
        if (bytes.size() < 20) return;
        std::uint32_t length = 0, type = 0;
        std::memcpy(&length, bytes.data() + 12, 4);
        std::memcpy(&type, bytes.data() + 16, 4);
        if (type != 0x4E4F534Au || length > bytes.size() - 20) return;
        text = bytes.subspan(20, length);
    }
    const JsonCounts counts = scan_json(text);
    budget.reserve(json_document_bytes(counts),
                   "the parsed JSON (" + std::to_string(counts.scalars + counts.strings + counts.containers) +
                       " values, " + std::to_string(counts.members) + " object members)");
    json doc;
    try {
        doc = json::parse(text.begin(), text.end());
    } catch (const json::exception& e) {
        throw SceneError(std::string("invalid JSON: ") + e.what());
    }
    check_document(doc);
    reserve_model(doc, budget);
}

}  // namespace tripla::detail
