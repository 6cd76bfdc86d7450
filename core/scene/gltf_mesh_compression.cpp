// EXT_meshopt_compression and KHR_draco_mesh_compression (scene/gltf_mesh_compression.h):
// the JSON step before tinygltf's parse, and the decoders after it.
#include "scene/gltf_mesh_compression.h"

#include <draco/compression/decode.h>
#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <utility>

#include "io/scene_error.h"
#include "scene/draco_stream_claims.h"
#include "scene/gltf_context.h"

namespace tripla::detail::mesh_compression {

namespace {

using nlohmann::json;

// Not gltf_context.h's fail, which this file does not include; the same one line.
[[noreturn]] void refuse(const std::string& msg) { throw SceneError(msg); }

constexpr std::string_view kMeshopt = "EXT_meshopt_compression";
constexpr std::string_view kDraco = "KHR_draco_mesh_compression";

// What a uri-less fallback buffer is given in place of its missing bytes. tinygltf 2.7
// (ParseBuffer) reads a buffer without a uri as the GLB's BIN chunk and refuses it when its
// byteLength exceeds the chunk ("Invalid `byteLength'. Must be equal or less than binary
// size"), which is always so for a fallback buffer, whose byteLength is the decoded size
// and which has no bytes in the file; in a .gltf it refuses any buffer without a uri.
// tinygltf has no option to skip a buffer, so the buffer is given a one-byte data URI before
// the parse: the parse then succeeds, no bufferView reads the byte (every view into a
// fallback buffer is decoded into a buffer of its own, and any other is refused), and the
// URI marks the buffer for those checks. A fallback buffer with a uri (gltfpack -cf writes
// a .fallback.bin) is left as it is.
constexpr std::string_view kFallbackStubUri = "data:application/octet-stream;base64,AA==";

// ---- before the parse -------------------------------------------------------------------

// Integers tinygltf keeps are ints (it truncates larger ones), so the extensions' indices,
// offsets and counts are checked here to be exact: integral, >= 0 and below 2^31.
void check_integer(const json& o, const char* key, bool required, const std::string& path) {
    const auto it = o.find(key);
    if (it == o.end()) {
        if (required) refuse("wrong type: " + path + "." + key + " is missing");
        return;
    }
    // An integral float (1.0) is accepted, as the JSON check accepts it for glTF's own
    // integers; std::floor, not a cast, decides, since casting 1e300 to an integer is undefined.
    const bool integral = it->is_number_unsigned() || (it->is_number_integer() && it->get<std::int64_t>() >= 0) ||
                          (it->is_number_float() && it->get<double>() >= 0 &&
                           std::floor(it->get<double>()) == it->get<double>());
    if (!integral) refuse("wrong type: " + path + "." + key + " must be a non-negative integer");
    if (it->get<double>() > std::numeric_limits<int>::max())
        refuse(path + "." + key + " is " + it->dump() + ", more than the 2^31 - 1 tripla reads");
}

void check_string(const json& o, const char* key, bool required, const std::string& path) {
    const auto it = o.find(key);
    if (it == o.end()) {
        if (required) refuse("wrong type: " + path + "." + key + " is missing");
        return;
    }
    if (!it->is_string()) refuse("wrong type: " + path + "." + key + " must be a string");
}

// o.extensions[name] when o is an object that has it, else nullptr.
const json* extension_of(const json& o, std::string_view name) {
    if (!o.is_object()) return nullptr;
    const auto ext = o.find("extensions");
    if (ext == o.end() || !ext->is_object()) return nullptr;
    const auto it = ext->find(name);
    return it == ext->end() ? nullptr : &*it;
}

void check_extension_objects(const json& doc) {
    if (const auto views = doc.find("bufferViews"); views != doc.end() && views->is_array())
        for (std::size_t i = 0; i < views->size(); ++i)
            if (const json* e = extension_of((*views)[i], kMeshopt)) {
                const std::string path = "bufferViews[" + std::to_string(i) + "].extensions." + std::string(kMeshopt);
                if (!e->is_object()) refuse("wrong type: " + path + " must be an object");
                check_integer(*e, "buffer", true, path);
                check_integer(*e, "byteOffset", false, path);
                check_integer(*e, "byteLength", true, path);
                check_integer(*e, "byteStride", true, path);
                check_integer(*e, "count", true, path);
                check_string(*e, "mode", true, path);
                check_string(*e, "filter", false, path);
            }
    if (const auto meshes = doc.find("meshes"); meshes != doc.end() && meshes->is_array())
        for (std::size_t m = 0; m < meshes->size(); ++m) {
            const json& mesh = (*meshes)[m];
            if (!mesh.is_object()) continue;
            const auto prims = mesh.find("primitives");
            if (prims == mesh.end() || !prims->is_array()) continue;
            for (std::size_t p = 0; p < prims->size(); ++p)
                if (const json* e = extension_of((*prims)[p], kDraco)) {
                    const std::string path = "meshes[" + std::to_string(m) + "].primitives[" + std::to_string(p) +
                                             "].extensions." + std::string(kDraco);
                    if (!e->is_object()) refuse("wrong type: " + path + " must be an object");
                    check_integer(*e, "bufferView", true, path);
                    check_integer((*prims)[p], "indices", false, "meshes[" + std::to_string(m) + "].primitives[" +
                                                                     std::to_string(p) + "]");
                    const auto attrs = e->find("attributes");
                    if (attrs == e->end() || !attrs->is_object())
                        refuse("wrong type: " + path + ".attributes must be an object");
                    for (const auto& [name, id] : attrs->items()) {
                        (void)id;
                        check_integer(*attrs, name.c_str(), true, path + ".attributes");
                    }
                }
        }
}

// Gives every uri-less fallback buffer kFallbackStubUri; true when one was changed.
bool stub_fallback_buffers(json& doc) {
    const auto buffers = doc.find("buffers");
    if (buffers == doc.end() || !buffers->is_array()) return false;
    bool changed = false;
    for (json& b : *buffers) {
        const json* e = extension_of(b, kMeshopt);
        if (e == nullptr || !e->is_object() || b.contains("uri")) continue;
        const auto fallback = e->find("fallback");
        if (fallback == e->end() || !fallback->is_boolean() || !fallback->get<bool>()) continue;
        b["uri"] = std::string(kFallbackStubUri);
        b["byteLength"] = 1;
        changed = true;
    }
    return changed;
}

// Where a Draco primitive's `indices` is kept during the parse. tinygltf 2.7 built without
// its own Draco support (as tripla uses it) refuses a primitive whose indices accessor has no
// bufferView ("accessor[N] invalid bufferView"), which is what the extension writes: the
// indices are in the Draco stream. So before the parse the index moves from the primitive
// into its extension object under this name, which no version of the extension defines,
// and decode_draco_primitive reads it from there.
constexpr const char* kDracoIndicesKey = "tripla_indices_accessor";

// Moves every Draco primitive's indices into its extension; true when one was moved.
bool move_draco_indices(json& doc) {
    const auto meshes = doc.find("meshes");
    if (meshes == doc.end() || !meshes->is_array()) return false;
    bool changed = false;
    for (json& mesh : *meshes) {
        if (!mesh.is_object()) continue;
        const auto prims = mesh.find("primitives");
        if (prims == mesh.end() || !prims->is_array()) continue;
        for (json& prim : *prims) {
            if (extension_of(prim, kDraco) == nullptr || !prim.contains("indices")) continue;
            prim["extensions"][kDraco][kDracoIndicesKey] = prim["indices"];
            prim.erase("indices");
            changed = true;
        }
    }
    return changed;
}

std::uint32_t read_u32(const unsigned char* p) {
    std::uint32_t v;
    std::memcpy(&v, p, 4);
    return v;
}

void write_u32(unsigned char* p, std::uint32_t v) { std::memcpy(p, &v, 4); }

// ---- after the parse --------------------------------------------------------------------

std::size_t size_of(const tinygltf::Value& o, const char* key, std::size_t fallback, const std::string& what) {
    if (!o.Has(key)) return fallback;
    const tinygltf::Value& v = o.Get(key);
    // Checked before the parse (check_integer) to be integers in [0, 2^31).
    if (!v.IsNumber() || v.GetNumberAsDouble() < 0) refuse(what + ": " + key + " must be a non-negative integer");
    return static_cast<std::size_t>(v.GetNumberAsDouble());
}

bool is_stub(const tinygltf::Buffer& b) { return b.uri == kFallbackStubUri; }

std::string num(std::size_t n) { return std::to_string(n); }

// Bytes [offset, offset + length) of buffer `buffer`, checked; `what` names the referrer.
std::span<const unsigned char> source_bytes(const tinygltf::Model& model, std::size_t buffer, std::size_t offset,
                                            std::size_t length, const std::string& what) {
    if (buffer >= model.buffers.size())
        refuse(what + " refers to buffer " + num(buffer) + ", but the file has " + num(model.buffers.size()) +
               " buffers");
    const tinygltf::Buffer& b = model.buffers[buffer];
    if (is_stub(b))
        refuse(what + " reads buffer " + num(buffer) +
               ", an EXT_meshopt_compression fallback buffer, which has no bytes in the file");
    std::size_t end = 0;
    if (length == 0) refuse(what + ": byteLength is 0");
    if (__builtin_add_overflow(offset, length, &end) || end > b.data.size())
        refuse(what + ": bytes [" + num(offset) + ", " + num(offset) + " + " + num(length) + ") are outside buffer " +
               num(buffer) + " of " + num(b.data.size()) + " bytes");
    return {b.data.data() + offset, length};
}

std::string meshopt_reason(int rc) {
    if (rc == -1) return "its header names an encoding version meshoptimizer 0.18 does not decode";
    if (rc == -2) return "the stream is truncated or malformed";
    return "the decoder returned " + std::to_string(rc);
}

void decode_meshopt_view(tinygltf::Model& model, std::size_t index, MemoryBudget& budget) {
    tinygltf::BufferView& view = model.bufferViews[index];
    const tinygltf::Value& e = view.extensions.at(std::string(kMeshopt));
    const std::string what = "bufferView " + num(index) + " (EXT_meshopt_compression)";
    if (!e.IsObject()) refuse(what + ": the extension must be an object");
    const std::size_t count = size_of(e, "count", 0, what);
    const std::size_t stride = size_of(e, "byteStride", 0, what);
    const std::string mode = e.Has("mode") && e.Get("mode").IsString() ? e.Get("mode").Get<std::string>() : "";
    const std::string filter =
        e.Has("filter") && e.Get("filter").IsString() ? e.Get("filter").Get<std::string>() : "NONE";
    // meshoptimizer asserts these instead of returning an error, so they are checked first.
    if (count == 0) refuse(what + ": count is 0");
    if (mode == "ATTRIBUTES") {
        if (stride == 0 || stride % 4 != 0 || stride > 256)
            refuse(what + ": byteStride " + num(stride) + " must be a multiple of 4 from 4 to 256 for ATTRIBUTES");
        if (view.byteStride != 0 && view.byteStride != stride)
            refuse(what + ": byteStride " + num(stride) + " differs from the bufferView's " + num(view.byteStride));
    } else if (mode == "TRIANGLES" || mode == "INDICES") {
        if (stride != 2 && stride != 4) refuse(what + ": byteStride " + num(stride) + " must be 2 or 4 for " + mode);
        if (mode == "TRIANGLES" && count % 3 != 0)
            refuse(what + ": count " + num(count) + " is not a multiple of 3 for TRIANGLES");
    } else {
        refuse(what + ": mode '" + mode + "' is not ATTRIBUTES, TRIANGLES or INDICES");
    }
    if (filter != "NONE") {
        if (mode != "ATTRIBUTES") refuse(what + ": filter " + filter + " is only allowed with mode ATTRIBUTES");
        if (filter == "OCTAHEDRAL") {
            if (stride != 4 && stride != 8)
                refuse(what + ": byteStride " + num(stride) + " must be 4 or 8 for OCTAHEDRAL");
        } else if (filter == "QUATERNION") {
            if (stride != 8) refuse(what + ": byteStride " + num(stride) + " must be 8 for QUATERNION");
        } else if (filter != "EXPONENTIAL") {
            refuse(what + ": filter '" + filter + "' is not NONE, OCTAHEDRAL, QUATERNION or EXPONENTIAL");
        }
    }
    const std::span<const unsigned char> source =
        source_bytes(model, size_of(e, "buffer", 0, what), size_of(e, "byteOffset", 0, what),
                     size_of(e, "byteLength", 0, what), what);
    const std::size_t size = count * stride;  // both below 2^31: no overflow in 64 bits
    budget.reserve(size, what + " decoded (" + num(count) + " elements of " + num(stride) + " bytes)");
    tinygltf::Buffer decoded;
    decoded.data.resize(size);
    int rc = 0;
    if (mode == "ATTRIBUTES")
        rc = meshopt_decodeVertexBuffer(decoded.data.data(), count, stride, source.data(), source.size());
    else if (mode == "TRIANGLES")
        rc = meshopt_decodeIndexBuffer(decoded.data.data(), count, stride, source.data(), source.size());
    else
        rc = meshopt_decodeIndexSequence(decoded.data.data(), count, stride, source.data(), source.size());
    if (rc != 0) {
        // Released first: the caller may read the view from its fallback instead.
        budget.release(size);
        refuse(what + ": cannot decode: " + meshopt_reason(rc));
    }
    if (filter == "OCTAHEDRAL")
        meshopt_decodeFilterOct(decoded.data.data(), count, stride);
    else if (filter == "QUATERNION")
        meshopt_decodeFilterQuat(decoded.data.data(), count, stride);
    else if (filter == "EXPONENTIAL")
        meshopt_decodeFilterExp(decoded.data.data(), count, stride);
    model.buffers.push_back(std::move(decoded));
    view.buffer = static_cast<int>(model.buffers.size() - 1);
    view.byteOffset = 0;
    view.byteLength = size;
    if (mode == "ATTRIBUTES") view.byteStride = stride;
}

// The buffer a compressed bufferView's own buffer/byteOffset/byteLength read when the file
// lets a loader skip the extension: not in extensionsRequired, and the view's own bytes are in
// the file (gltfpack -cf writes them to a .fallback.bin; gltfpack -c writes a fallback buffer
// without a uri, which the stub marks). -1 when the file has no such fallback.
int readable_fallback(const tinygltf::Model& model, const tinygltf::BufferView& view) {
    if (std::find(model.extensionsRequired.begin(), model.extensionsRequired.end(), kMeshopt) !=
        model.extensionsRequired.end())
        return -1;
    if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model.buffers.size()) return -1;
    const tinygltf::Buffer& b = model.buffers[static_cast<std::size_t>(view.buffer)];
    std::size_t end = 0;
    if (is_stub(b) || view.byteLength == 0 || __builtin_add_overflow(view.byteOffset, view.byteLength, &end) ||
        end > b.data.size())
        return -1;
    return view.buffer;
}

// One attribute of a Draco primitive: its name, Draco unique id and glTF accessor.
struct DracoAttribute {
    std::string name;
    std::uint32_t id = 0;
    int accessor = -1;
    int components = 0;
    int component_type = 0;  // the accessor's, which the decoded values are written in
    std::size_t count = 0;
    std::size_t bytes = 0;  // decoded, padded to 4
};

std::size_t component_bytes(int component_type) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return 4;
        default:
            return 0;
    }
}

// Writes `count` values of `att` as T (Draco converts from its own type, scaling between
// normalized integers and floats where its attribute is normalized); false when Draco
// cannot (a value out of T's range).
template <class T>
bool write_values(const draco::PointAttribute& att, std::size_t count, int components, unsigned char* out) {
    T value[4];
    const std::size_t element = sizeof(T) * static_cast<std::size_t>(components);
    for (std::size_t i = 0; i < count; ++i) {
        if (!att.ConvertValue<T>(att.mapped_index(draco::PointIndex(static_cast<std::uint32_t>(i))),
                                 static_cast<std::int8_t>(components), value))
            return false;
        std::memcpy(out + i * element, value, element);
    }
    return true;
}

bool write_attribute(const draco::PointAttribute& att, const DracoAttribute& a, unsigned char* out) {
    switch (a.component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
            return write_values<std::int8_t>(att, a.count, a.components, out);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return write_values<std::uint8_t>(att, a.count, a.components, out);
        case TINYGLTF_COMPONENT_TYPE_SHORT:
            return write_values<std::int16_t>(att, a.count, a.components, out);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return write_values<std::uint16_t>(att, a.count, a.components, out);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
            return write_values<std::uint32_t>(att, a.count, a.components, out);
        default:
            return write_values<float>(att, a.count, a.components, out);
    }
}

const tinygltf::Accessor& accessor_at(const tinygltf::Model& model, int index, const std::string& what) {
    if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size())
        refuse(what + " refers to accessor " + std::to_string(index) + ", but the file has " +
               num(model.accessors.size()) + " accessors");
    return model.accessors[static_cast<std::size_t>(index)];
}

// A new tightly packed bufferView of `length` bytes at `offset` of buffer `buffer`, and an
// accessor over it like `like` (its type, count, componentType and normalized) without a
// sparse part: the index of the accessor.
int add_plain_accessor(tinygltf::Model& model, const tinygltf::Accessor& like, int buffer, std::size_t offset,
                       std::size_t length) {
    tinygltf::BufferView v;
    v.buffer = buffer;
    v.byteOffset = offset;
    v.byteLength = length;
    model.bufferViews.push_back(v);
    tinygltf::Accessor a = like;
    a.bufferView = static_cast<int>(model.bufferViews.size() - 1);
    a.byteOffset = 0;
    a.sparse = {};
    a.extensions.clear();
    model.accessors.push_back(a);
    return static_cast<int>(model.accessors.size() - 1);
}

void decode_draco_primitive(tinygltf::Model& model, std::size_t mesh_index, std::size_t prim_index,
                            MemoryBudget& budget) {
    const std::string what =
        "mesh " + num(mesh_index) + " primitive " + num(prim_index) + " (KHR_draco_mesh_compression)";
    const tinygltf::Value& e = model.meshes[mesh_index].primitives[prim_index].extensions.at(std::string(kDraco));
    if (!e.IsObject()) refuse(what + ": the extension must be an object");
    std::vector<DracoAttribute> attributes;
    std::size_t vertex_count = 0;
    std::size_t index_count = 0;
    int indices_accessor = -1;
    std::span<const unsigned char> stream;
    std::size_t view_index = 0;
    {
        const tinygltf::Primitive& prim = model.meshes[mesh_index].primitives[prim_index];
        if (prim.mode != -1 && prim.mode != TINYGLTF_MODE_TRIANGLES)
            refuse(what + ": mode " + std::to_string(prim.mode) + " is not TRIANGLES (Draco decodes triangle lists)");
        if (!e.Has("attributes") || !e.Get("attributes").IsObject())
            refuse(what + ": the extension has no attributes");
        const tinygltf::Value& ids = e.Get("attributes");
        for (const auto& [name, accessor] : prim.attributes) {
            if (!ids.Has(name)) continue;  // not compressed: read from its own accessor
            DracoAttribute a;
            a.name = name;
            a.id = static_cast<std::uint32_t>(size_of(ids, name.c_str(), 0, what + ": attributes"));
            a.accessor = accessor;
            const tinygltf::Accessor& acc = accessor_at(model, accessor, what + " " + name);
            a.components = components_of(acc.type);
            a.component_type = acc.componentType;
            a.count = acc.count;
            const std::size_t size = component_bytes(acc.componentType);
            if (size == 0)
                refuse(what + ": accessor " + std::to_string(accessor) + " (" + name + "): componentType " +
                       std::to_string(acc.componentType) + " is not a glTF type");
            a.bytes = (a.count * static_cast<std::size_t>(std::max(a.components, 1)) * size + 3) / 4 * 4;
            if (a.components == 0)
                refuse(what + ": accessor " + std::to_string(accessor) + " (" + name +
                       ") must be SCALAR or VEC2..VEC4");
            if (!attributes.empty() && a.count != vertex_count)
                refuse(what + ": accessor " + std::to_string(accessor) + " (" + name + ") has count " +
                       num(a.count) + ", but accessor " + std::to_string(attributes.front().accessor) + " (" +
                       attributes.front().name + ") has " + num(vertex_count));
            vertex_count = a.count;
            attributes.push_back(a);
        }
        if (attributes.empty()) refuse(what + ": none of the primitive's attributes is in the extension's attributes");
        indices_accessor =
            e.Has(kDracoIndicesKey) ? static_cast<int>(size_of(e, kDracoIndicesKey, 0, what)) : prim.indices;
        if (indices_accessor < 0) refuse(what + ": has no indices accessor (the extension requires one)");
        index_count = accessor_at(model, indices_accessor, what + " indices").count;
        view_index = size_of(e, "bufferView", 0, what);
        if (view_index >= model.bufferViews.size())
            refuse(what + " refers to bufferView " + num(view_index) + ", but the file has " +
                   num(model.bufferViews.size()) + " buffer views");
        const tinygltf::BufferView& v = model.bufferViews[view_index];
        stream = source_bytes(model, static_cast<std::size_t>(std::max(v.buffer, 0)), v.byteOffset, v.byteLength,
                              what + " bufferView " + num(view_index));
    }
    // The stream's own counts, which libdraco allocates from before it reads what they
    // count (draco_stream_claims.h), must be the accessors': then the estimate below bounds
    // what it allocates.
    DracoStreamClaims claims;
    const std::string stream_what = "the Draco stream in bufferView " + num(view_index);
    if (const std::string why = read_draco_stream_claims(stream, claims); !why.empty())
        refuse(what + ": cannot decode " + stream_what + ": it " + why);
    if (static_cast<std::uint64_t>(claims.faces) * 3 != index_count)
        refuse(what + ": " + stream_what + " claims " + num(claims.faces) + " triangles, but indices accessor " +
               std::to_string(indices_accessor) + " has count " + num(index_count) + " (" + num(index_count / 3) +
               " triangles)");
    if (claims.edgebreaker ? claims.vertices > vertex_count : claims.vertices != vertex_count)
        refuse(what + ": " + stream_what + " claims " + num(claims.vertices) +
               (claims.edgebreaker ? " encoded vertices, more than" : " points, but") + " accessor " +
               std::to_string(attributes.front().accessor) + " (" + attributes.front().name + ") has count " +
               num(vertex_count));
    // The estimate from the glTF's counts, before Draco allocates anything: the values (in
    // the accessors' types) and uint32 indices kept, and Draco's own mesh while it lives (its
    // attribute values, a point-to-value map per attribute and its faces), about as much
    // again, plus an edgebreaker stream's corner table (a vertex and an opposite corner for
    // each of 3 corners a face: 24 bytes, CornerTable::Reset).
    // The counts are below 2^31 (checked before the parse): no overflow in 64 bits.
    std::uint64_t kept = 4 * static_cast<std::uint64_t>(index_count);
    for (const DracoAttribute& a : attributes) kept += a.bytes;
    const std::uint64_t transient = kept + 4 * static_cast<std::uint64_t>(vertex_count) * attributes.size() +
                                    (claims.edgebreaker ? 8 * static_cast<std::uint64_t>(index_count) : 0);
    budget.reserve(kept + transient, what + " decoded (" + num(vertex_count) + " vertices, " + num(index_count / 3) +
                                         " triangles)");
    tinygltf::Buffer decoded;
    {
        draco::DecoderBuffer in;
        in.Init(reinterpret_cast<const char*>(stream.data()), stream.size());
        draco::Decoder decoder;
        draco::StatusOr<std::unique_ptr<draco::Mesh>> result = decoder.DecodeMeshFromBuffer(&in);
        if (!result.ok())
            refuse(what + ": cannot decode the Draco stream in bufferView " + num(view_index) + ": " +
                   result.status().error_msg_string());
        const std::unique_ptr<draco::Mesh> mesh = std::move(result).value();
        if (mesh == nullptr) refuse(what + ": the Draco stream holds no mesh");
        if (mesh->num_points() != vertex_count)
            refuse(what + ": the Draco stream has " + num(mesh->num_points()) + " points, but accessor " +
                   std::to_string(attributes.front().accessor) + " (" + attributes.front().name + ") has count " +
                   num(vertex_count));
        if (static_cast<std::size_t>(mesh->num_faces()) * 3 != index_count)
            refuse(what + ": the Draco stream has " + num(mesh->num_faces()) + " triangles, but indices accessor " +
                   std::to_string(indices_accessor) + " has count " + num(index_count) + " (" +
                   num(index_count / 3) + " triangles)");
        decoded.data.resize(static_cast<std::size_t>(kept));
        unsigned char* out = decoded.data.data();
        for (const DracoAttribute& a : attributes) {
            const draco::PointAttribute* att = mesh->GetAttributeByUniqueId(a.id);
            if (att == nullptr)
                refuse(what + ": " + a.name + " names Draco attribute " + std::to_string(a.id) +
                       ", which the stream does not have");
            if (att->num_components() != a.components)
                refuse(what + ": Draco attribute " + std::to_string(a.id) + " (" + a.name + ") has " +
                       std::to_string(att->num_components()) + " components, but accessor " +
                       std::to_string(a.accessor) + " has " + std::to_string(a.components));
            if (!write_attribute(*att, a, out))
                refuse(what + ": Draco attribute " + std::to_string(a.id) + " (" + a.name +
                       ") has values outside accessor " + std::to_string(a.accessor) + "'s componentType");
            out += a.bytes;
        }
        for (draco::FaceIndex f(0); f < mesh->num_faces(); ++f, out += 12) {
            const draco::Mesh::Face& face = mesh->face(f);
            const std::uint32_t corners[3] = {face[0].value(), face[1].value(), face[2].value()};
            std::memcpy(out, corners, 12);
        }
    }
    budget.release(transient);
    model.buffers.push_back(std::move(decoded));
    const int buffer = static_cast<int>(model.buffers.size() - 1);
    std::size_t offset = 0;
    for (const DracoAttribute& a : attributes) {
        const tinygltf::Accessor like = model.accessors[static_cast<std::size_t>(a.accessor)];
        const int acc = add_plain_accessor(model, like, buffer, offset, a.bytes);
        model.meshes[mesh_index].primitives[prim_index].attributes[a.name] = acc;
        offset += a.bytes;
    }
    tinygltf::Accessor indices = model.accessors[static_cast<std::size_t>(indices_accessor)];
    indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    indices.normalized = false;
    model.meshes[mesh_index].primitives[prim_index].indices =
        add_plain_accessor(model, indices, buffer, offset, 4 * index_count);
}

}  // namespace

}  // namespace tripla::detail::mesh_compression

namespace tripla::detail {

std::vector<unsigned char> prepare_compressed_meshes(std::span<const unsigned char> bytes, MemoryBudget& budget) {
    using namespace mesh_compression;
    const bool glb = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
    std::size_t json_begin = 0, json_end = bytes.size();
    if (glb) {
        // A header too short or a chunk past the end is left to tinygltf's own message.
        if (bytes.size() < 20) return {};
        json_begin = 20;
        json_end = json_begin + read_u32(bytes.data() + 12);
        if (json_end > bytes.size()) return {};
    }
    const std::string_view text(reinterpret_cast<const char*>(bytes.data()) + json_begin, json_end - json_begin);
    if (text.find(kMeshopt) == std::string_view::npos && text.find(kDraco) == std::string_view::npos) return {};
    json doc = json::parse(text, nullptr, false);
    if (doc.is_discarded() || !doc.is_object()) return {};  // check_gltf_json has said why
    check_extension_objects(doc);
    const bool stubbed = stub_fallback_buffers(doc);
    const bool moved = move_draco_indices(doc);
    if (!stubbed && !moved) return {};
    std::string rewritten = doc.dump(-1, ' ', false, json::error_handler_t::replace);
    std::vector<unsigned char> out;
    if (!glb) {
        budget.reserve(rewritten.size(), "the JSON with its meshopt fallback buffers marked");
        out.assign(rewritten.begin(), rewritten.end());
        return out;
    }
    // The GLB again: header, the new JSON chunk (padded with spaces to 4 bytes, as GLB
    // requires), then the file's other chunks unchanged.
    rewritten.resize((rewritten.size() + 3) / 4 * 4, ' ');
    const std::size_t rest = bytes.size() - json_end;
    const std::size_t total = 20 + rewritten.size() + rest;
    if (total > std::numeric_limits<std::uint32_t>::max()) refuse("larger than 4 GiB, which tinygltf cannot read");
    budget.reserve(total, "the GLB with its meshopt fallback buffers marked");
    out.resize(total);
    std::memcpy(out.data(), bytes.data(), 8);  // magic and version
    write_u32(out.data() + 8, static_cast<std::uint32_t>(total));
    write_u32(out.data() + 12, static_cast<std::uint32_t>(rewritten.size()));
    std::memcpy(out.data() + 16, "JSON", 4);
    std::memcpy(out.data() + 20, rewritten.data(), rewritten.size());
    if (rest != 0) std::memcpy(out.data() + 20 + rewritten.size(), bytes.data() + json_end, rest);
    return out;
}

void decode_compressed_meshes(tinygltf::Model& model, MemoryBudget& budget, std::vector<std::string>& warnings) {
    using namespace mesh_compression;
    const std::string meshopt(kMeshopt), draco(kDraco);
    // model.bufferViews grows while Draco primitives are decoded: its size is taken first.
    const std::size_t file_views = model.bufferViews.size();
    for (std::size_t i = 0; i < file_views; ++i) {
        if (model.bufferViews[i].extensions.count(meshopt) == 0) continue;
        const int fallback = readable_fallback(model, model.bufferViews[i]);
        if (fallback < 0) {
            decode_meshopt_view(model, i, budget);
            continue;
        }
        // The extension says a loader may read the fallback when it does not decode the
        // stream; a stream it cannot decode is read so too, with a warning, since the file
        // still renders as its author meant. Over-budget stays an error: it is not the stream's fault.
        try {
            decode_meshopt_view(model, i, budget);
        } catch (const MemoryBudgetError&) {
            throw;
        } catch (const SceneError& e) {
            warnings.push_back(std::string(e.what()) + "; read from its fallback in buffer " +
                               std::to_string(fallback) + " instead");
        }
    }
    for (std::size_t i = 0; i < file_views; ++i) {
        const tinygltf::BufferView& v = model.bufferViews[i];
        if (v.buffer >= 0 && static_cast<std::size_t>(v.buffer) < model.buffers.size() &&
            is_stub(model.buffers[static_cast<std::size_t>(v.buffer)]))
            refuse("bufferView " + num(i) + " refers to buffer " + std::to_string(v.buffer) +
                   ", an EXT_meshopt_compression fallback buffer without bytes in the file, but is not compressed "
                   "itself");
    }
    for (std::size_t m = 0; m < model.meshes.size(); ++m)
        for (std::size_t p = 0; p < model.meshes[m].primitives.size(); ++p)
            if (model.meshes[m].primitives[p].extensions.count(draco) != 0) decode_draco_primitive(model, m, p, budget);
}

}  // namespace tripla::detail
