#pragma once
/// Where a texture is looked up: which TEXCOORD_n set it reads (textureInfo.texCoord, or
/// KHR_texture_transform's texCoord override) and the extension's affine uv transform,
/// applied per texture after interpolation. Values only; thread safe.
///
/// KHR_texture_transform: uv' = T(offset) · R(rotation) · S(scale) · uv, with
///   u' = cos·sx·u + sin·sy·v + offset.x,   v' = -sin·sx·u + cos·sy·v + offset.y,
/// i.e. R rotates the uvs counter-clockwise in glTF's uv space (v down), as the
/// extension's own example (offset [0, 1], rotation π/2, scale 0.5 maps [0,1]² onto the
/// lower-left quadrant) and Blender's Mapping-node conversion (io_scene_gltf2,
/// texture_transform_blender_to_gltf) both require —
/// tests/unit/scene/gltf_extensions_test.cpp, TextureTransformMatchesTheSpecExample.
#include <array>
#include <cstdint>

#include "scene/mesh.h"

namespace tripla {

/// UV sets a texture may read: TEXCOORD_0 .. TEXCOORD_7. Blender writes at most 8 UV maps;
/// a texture naming a higher set is dropped with a warning (its factor used alone).
inline constexpr std::uint32_t kMaxUvSets = 8;

struct TextureMapping {
    std::uint32_t uv_set = 0;
    /// Rows of the 2x3 matrix: u' = m[0] u + m[1] v + m[2], v' = m[3] u + m[4] v + m[5].
    std::array<float, 6> m{1, 0, 0, 0, 1, 0};
    bool identity = true;  ///< m is the identity: apply() returns uv unchanged

    TexCoord apply(TexCoord uv) const noexcept {
        if (identity) return uv;
        return {m[0] * uv.u + m[1] * uv.v + m[2], m[3] * uv.u + m[4] * uv.v + m[5]};
    }
};

/// The mapping of KHR_texture_transform's offset, rotation (radians) and scale, reading
/// set `uv_set`. Computed in double, each coefficient rounded once to float.
TextureMapping texture_transform(std::uint32_t uv_set, double offset_u, double offset_v,
                                 double rotation, double scale_u, double scale_v) noexcept;

/// The interpolated uv sets at a surface point; only the sets the scene stores are filled
/// (the rest stay 0, and no texture reads them).
struct SurfaceUvs {
    /// Declared so that SurfaceUvs is no aggregate: `{u, v}` stays a TexCoord in overloads.
    SurfaceUvs() noexcept = default;
    std::array<TexCoord, kMaxUvSets> set{};

    /// The uv a texture with `mapping` is sampled at.
    TexCoord at(const TextureMapping& mapping) const noexcept {
        return mapping.apply(set[mapping.uv_set < kMaxUvSets ? mapping.uv_set : 0]);
    }
};

}  // namespace tripla
