#pragma once
// Builds small glTF documents in memory for the loader tests: a JSON document plus one
// binary buffer that becomes a base64 data URI, loaded with load_gltf_from_memory.
#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scene/gltf_load.h"

namespace tripla::test {

inline std::string base64(const std::vector<unsigned char>& in) {
    static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    std::size_t i = 0;
    for (; i + 2 < in.size(); i += 3) {
        const unsigned v = (in[i] << 16u) | (in[i + 1] << 8u) | in[i + 2];
        out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], k[v & 63]};
    }
    if (i + 1 == in.size()) {
        const unsigned v = in[i] << 16u;
        out += {k[v >> 18], k[(v >> 12) & 63], '=', '='};
    } else if (i + 2 == in.size()) {
        const unsigned v = (in[i] << 16u) | (in[i + 1] << 8u);
        out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], '='};
    }
    return out;
}

struct TestGltf {
    nlohmann::json doc = {{"asset", {{"version", "2.0"}}},
                          {"scene", 0},
                          {"scenes", {{{"nodes", nlohmann::json::array()}}}},
                          {"nodes", nlohmann::json::array()},
                          {"meshes", nlohmann::json::array()},
                          {"accessors", nlohmann::json::array()},
                          {"bufferViews", nlohmann::json::array()}};
    std::vector<unsigned char> bin;

    int view(const void* data, std::size_t size, int stride = 0) {
        while (bin.size() % 4) bin.push_back(0);
        nlohmann::json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", size}};
        if (stride) v["byteStride"] = stride;
        const auto* p = static_cast<const unsigned char*>(data);
        bin.insert(bin.end(), p, p + size);
        doc["bufferViews"].push_back(v);
        return static_cast<int>(doc["bufferViews"].size()) - 1;
    }
    int accessor(int view_index, int component_type, std::size_t count, const char* type) {
        doc["accessors"].push_back({{"bufferView", view_index},
                                    {"componentType", component_type},
                                    {"count", count},
                                    {"type", type}});
        return static_cast<int>(doc["accessors"].size()) - 1;
    }
    int positions(const std::vector<float>& xyz) {
        return accessor(view(xyz.data(), xyz.size() * 4), 5126, xyz.size() / 3, "VEC3");
    }
    int indices(const std::vector<std::uint16_t>& idx) {
        return accessor(view(idx.data(), idx.size() * 2), 5123, idx.size(), "SCALAR");
    }
    // A mesh of one primitive; returns the mesh index.
    int mesh(nlohmann::json primitive) {
        doc["meshes"].push_back({{"primitives", {primitive}}});
        return static_cast<int>(doc["meshes"].size()) - 1;
    }
    int mesh(int position_accessor, int index_accessor = -1, int mode = 4) {
        nlohmann::json p = {{"attributes", {{"POSITION", position_accessor}}}, {"mode", mode}};
        if (index_accessor >= 0) p["indices"] = index_accessor;
        return mesh(p);
    }
    // A mesh from positions then indices (in that order, so POSITION is the lower accessor;
    // `mesh(positions(..), indices(..))` would leave the order to the compiler).
    int mesh_of(const std::vector<float>& xyz, const std::vector<std::uint16_t>& idx) {
        const int pos = positions(xyz);
        return mesh(pos, indices(idx));
    }
    // A root node (added to scene 0).
    int root(nlohmann::json node) {
        doc["nodes"].push_back(node);
        const int n = static_cast<int>(doc["nodes"].size()) - 1;
        doc["scenes"][0]["nodes"].push_back(n);
        return n;
    }
    std::string text() const {
        nlohmann::json d = doc;
        if (!bin.empty())
            d["buffers"] = {{{"byteLength", bin.size()},
                             {"uri", "data:application/octet-stream;base64," + base64(bin)}}};
        return d.dump();
    }
    Scene load(const LoadOptions& options = {}) const {
        const std::string t = text();
        return load_gltf_from_memory({reinterpret_cast<const unsigned char*>(t.data()), t.size()},
                                     "test.gltf", ".", options);
    }
    // The loader's error message, or "" when it loads.
    std::string error() const {
        try {
            load();
        } catch (const SceneError& e) {
            return e.what();
        }
        return "";
    }
};

// The two triangles of the unit square in z = 0, counter-clockwise seen from +z.
inline const std::vector<float> kSquare = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};

}  // namespace tripla::test
