#include "scene/tangents.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <unordered_map>

namespace tripla {

namespace {

/// A vertex's identity for welding: position, normal and uv, compared bit for bit (as
/// MikkTSpace compares them), with -0 and +0 made equal.
struct WeldKey {
    std::array<std::uint64_t, 8> bits;
    friend bool operator==(const WeldKey&, const WeldKey&) = default;
};

struct WeldKeyHash {
    std::size_t operator()(const WeldKey& k) const noexcept {
        std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a over the words
        for (const std::uint64_t w : k.bits) {
            h ^= w;
            h *= 0x100000001b3ull;
        }
        return static_cast<std::size_t>(h ^ (h >> 32));
    }
};

std::uint64_t key_bits(double x) noexcept { return std::bit_cast<std::uint64_t>(x + 0.0); }

Vec3d project_normalized(Vec3d v, Vec3d n) noexcept {
    const Vec3d p = v - dot(n, v) * n;
    const double len = length(p);
    return len > 0 && std::isfinite(len) ? p / len : Vec3d{0, 0, 0};
}

/// A unit vector orthogonal to n (any), for corners without a usable face tangent.
Vec3d any_orthogonal(Vec3d n) noexcept {
    const Vec3d a = std::abs(n.x) < 0.9 ? Vec3d{1, 0, 0} : Vec3d{0, 1, 0};
    const Vec3d t = project_normalized(a, n);
    return dot(t, t) > 0 ? t : Vec3d{1, 0, 0};
}

}  // namespace

std::vector<VertexTangent> mikktspace_tangents(const TangentMeshView& mesh) {
    const std::size_t corner_count = mesh.corners.size() - mesh.corners.size() % 3;
    const auto uv_of = [&](std::uint32_t v) {
        // (u, -v): the bitangent runs along decreasing v (tangents.h, "Convention").
        return std::array<double, 2>{mesh.uvs[2 * v], -mesh.uvs[2 * v + 1]};
    };

    // 1. Weld corners by value.
    std::unordered_map<WeldKey, std::uint32_t, WeldKeyHash> weld;
    weld.reserve(corner_count);
    std::vector<std::uint32_t> welded(corner_count);
    for (std::size_t c = 0; c < corner_count; ++c) {
        const std::uint32_t v = mesh.corners[c];
        const Vec3d p = mesh.positions[v], n = mesh.normals[v];
        const WeldKey key{{key_bits(p.x), key_bits(p.y), key_bits(p.z), key_bits(n.x),
                           key_bits(n.y), key_bits(n.z), key_bits(mesh.uvs[2 * v]),
                           key_bits(mesh.uvs[2 * v + 1])}};
        welded[c] = weld.try_emplace(key, static_cast<std::uint32_t>(weld.size())).first->second;
    }

    // 2.-3. Face tangents, projected and angle-weighted into (vertex, orientation) groups:
    // group 2 * vertex + 1 holds orientation +1, 2 * vertex orientation -1.
    std::vector<Vec3d> group_sum(2 * weld.size(), Vec3d{0, 0, 0});
    // Per corner: 1 = orientation +1, 0 = orientation -1, 2 = uv-degenerate face.
    std::vector<unsigned char> corner_state(corner_count, 2);
    for (std::size_t f = 0; f < corner_count / 3; ++f) {
        const std::uint32_t i0 = mesh.corners[3 * f], i1 = mesh.corners[3 * f + 1],
                            i2 = mesh.corners[3 * f + 2];
        const Vec3d e1 = mesh.positions[i1] - mesh.positions[i0];
        const Vec3d e2 = mesh.positions[i2] - mesh.positions[i0];
        const auto t0 = uv_of(i0), t1 = uv_of(i1), t2 = uv_of(i2);
        const double du1 = t1[0] - t0[0], dv1 = t1[1] - t0[1];
        const double du2 = t2[0] - t0[0], dv2 = t2[1] - t0[1];
        // Mikkelsen 2008, §4.3 (the thesis's vOs): P(u, v) over the face has
        // dP/du = (dv2 e1 - dv1 e2) / A with A the signed uv area du1 dv2 - dv1 du2;
        // the sign of A is the face's orientation, and A = 0 (uv-degenerate) gives no
        // tangent (MikkTSpace counts such faces as not orientation preserving).
        const double area = du1 * dv2 - dv1 * du2;
        const bool positive = area > 0;
        if (!(area != 0) || !std::isfinite(area)) continue;
        Vec3d dpdu = dv2 * e1 - dv1 * e2;
        if (!positive) dpdu = -dpdu;  // dP/du = vOs / A: A < 0 flips it
        const double dpdu_len = length(dpdu);
        if (!(dpdu_len > 0) || !std::isfinite(dpdu_len)) continue;
        for (int k = 0; k < 3; ++k) corner_state[3 * f + k] = positive ? 1 : 0;
        dpdu = dpdu / dpdu_len;
        const std::uint32_t idx[3] = {i0, i1, i2};
        for (int k = 0; k < 3; ++k) {
            const Vec3d n = mesh.normals[idx[k]];
            const Vec3d p = mesh.positions[idx[k]];
            const Vec3d t = project_normalized(dpdu, n);
            // §4.4: the corner's weight is its angle, measured between the two edges
            // projected onto the tangent plane of the vertex normal.
            const Vec3d a = project_normalized(mesh.positions[idx[(k + 1) % 3]] - p, n);
            const Vec3d b = project_normalized(mesh.positions[idx[(k + 2) % 3]] - p, n);
            const double angle = std::acos(std::clamp(dot(a, b), -1.0, 1.0));
            const std::size_t g = 2 * std::size_t{welded[3 * f + k]} + (positive ? 1 : 0);
            group_sum[g] = group_sum[g] + angle * t;
        }
    }

    std::vector<VertexTangent> out(corner_count);
    for (std::size_t c = 0; c < corner_count; ++c) {
        const std::size_t vertex = welded[c];
        const Vec3d n = mesh.normals[mesh.corners[c]];
        // A uv-degenerate face takes a tangent space of its vertex (the positive group
        // first), as MikkTSpace gives such faces their neighbours' tangent spaces.
        bool positive = corner_state[c] != 0;
        Vec3d t = project_normalized(group_sum[2 * vertex + (positive ? 1 : 0)], n);
        if (!(dot(t, t) > 0)) {
            const Vec3d other = project_normalized(group_sum[2 * vertex + (positive ? 0 : 1)], n);
            if (dot(other, other) > 0) {
                t = other;
                if (corner_state[c] == 2) positive = !positive;
            }
        }
        if (!(dot(t, t) > 0)) t = any_orthogonal(n);
        out[c] = {static_cast<Vec3f>(t), positive ? 1.0f : -1.0f};
    }
    return out;
}

}  // namespace tripla
