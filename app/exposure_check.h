#pragma once
// `--exposure` on a finished render: tripla never writes a pixel that is not finite, so an
// exposure that pushes radiance past float's range fails the run (nothing is written) with
// the count of such pixels and the largest exposure that would have fitted.
#include <string>
#include <vector>

namespace tripla::app {

/// Multiplies `rgb` (interleaved R, G, B) by 2^ev (image/exposure.h). Returns empty when
/// every value is still finite, else the one-line reason ("--exposure 45: 596 of 307200
/// pixels overflow a float ..."), and `rgb` must not be written.
std::string apply_checked_exposure(std::vector<float>& rgb, double ev);

}  // namespace tripla::app
