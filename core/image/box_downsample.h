#pragma once
/// box_downsample: each output pixel is the plain mean of a `block` x `block` square of input
/// pixels (the last row and column of blocks cover what is left, averaged over the pixels they
/// actually hold). Every channel is averaged, names are kept.
///
/// Why: a render's per-pixel noise hides a bias of a few percent in rel_mse, but averaging
/// a block of n pixels divides the noise's contribution to rel_mse by n and leaves a
/// smooth bias where it is, so comparing block means finds local biases (a wrong Fresnel
/// term on a few spheres, a missing light) that the full-resolution rel_mse cannot —
/// tests/regression/README.md has the measured numbers.
/// NaN/Inf: a block containing a non-finite value gets that value (IEEE sums propagate
/// it), so image_metrics still counts it as non-finite. Sums in double. Pure, thread safe.
#include "image/image.h"

namespace tripla {

/// Throws std::invalid_argument unless block >= 1 and the image is non-empty.
Image box_downsample(const Image& image, int block);

}  // namespace tripla
