#pragma once
/// The result of one ray-triangle test: distance and the barycentric weights of vertices 1
/// (beta) and 2 (gamma); vertex 0 gets 1 - beta - gamma (RAYS.md's u, v).
namespace tripla {

struct TriHit {
    float t = 0.0f;
    float beta = 0.0f;
    float gamma = 0.0f;
};

}  // namespace tripla
