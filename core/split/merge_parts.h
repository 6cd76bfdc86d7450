#pragma once
/// `tripla merge`: puts the parts of a split render (render_part.h) back into the whole
/// image, after checking that they belong together.
///
/// Parts belong together when they agree on scene hash, seed, intersector, camera, depth,
/// environment, resolution, spp, light units, shading, exposure, instancing, BVH quality
/// and channels (every option that can change the image's values); when no two of them hold the same sample of
/// the same pixel; when together they hold every sample [0, spp) of every pixel; and when
/// every R, G and B value is finite (tripla writes no other, so a part holding NaN or inf
/// is damaged).
/// Otherwise PartError, naming the files (and the first pixel without all its samples).
///
/// A pixel that one part holds with all its samples is copied, so merging crops gives the
/// whole render bit for bit. A pixel that several parts hold (sample ranges) is their mean
/// weighted by sample count, n_k / spp, in double (Z: by the hits of Z.hits), so it equals
/// the whole render to float rounding: each part's mean was rounded to float once, the
/// merge rounds once more (tests/unit/render/split_merge_test.cpp states the bound).
/// Deterministic: the result does not depend on the order of the parts' pixels, only on
/// the parts. Thread safe (values only).
#include <span>
#include <vector>

#include "split/render_part.h"

namespace tripla {

struct MergedRender {
    RenderPart whole;             ///< the full image with its metadata (tripla:parts = count)
    PartInfo info;                ///< of the whole: times and rays summed, threads the most
    std::vector<PartInfo> parts;  ///< in the order given
};

/// Throws PartError when the parts do not belong together (see above) or `parts` is empty.
MergedRender merge_parts(std::span<const RenderPart> parts);

}  // namespace tripla
