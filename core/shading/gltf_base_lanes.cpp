#include "shading/gltf_base_lanes.h"

namespace tripla {

using gltf_lanes::load_rows;
using gltf_lanes::store_rows;

void gltf_base_vertex_x8(const GltfBaseLanes& params, const Vec3Lanes& wo, const Vec3Lanes& light_wi,
                         const float (&u)[3][8], GltfBaseVertexLanes& out) noexcept {
    const V8 o = load_rows(wo), light = load_rows(light_wi);
    store_rows(out.light_f, gltf_base_eval_x8(params, o, light));
    _mm256_store_ps(out.light_pdf, gltf_base_pdf_x8(params, o, light));
    GltfSampleLanes s;
    out.sampled = gltf_base_sample_x8(params, o, _mm256_loadu_ps(u[0]), _mm256_loadu_ps(u[1]), _mm256_loadu_ps(u[2]), s);
    store_rows(out.wi, s.wi);
    store_rows(out.weight, s.weight);
    _mm256_store_ps(out.pdf, s.pdf);
}

}  // namespace tripla
