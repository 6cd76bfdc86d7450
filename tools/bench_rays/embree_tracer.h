#pragma once
// Embree 3 on the same triangles and rays, for the in-run speed ratio and the ray-by-ray
// agreement (compiled only when CMake finds embree; TRIPLA_HAVE_EMBREE). One geometry, the
// scene triangles in primID order, so Embree's primID is RAYS.md's; or (--instances) Embree's
// own two levels: one scene per prototype in object space, one RTC_GEOMETRY_TYPE_INSTANCE
// per instance with its float world_from_object, and the flattened triangles as one geometry
// beside them, a hit reporting the tripla Scene's triangle index. Default scene flags; the
// build quality is Embree's default (medium: what an Embree user gets without tuning) unless
// asked (high: spatial splits, Embree's best trees for triangles).
#include <cstddef>
#include <memory>
#include <vector>

#include "geom/ray.h"
#include "geom/triangle.h"
#include "ray_io.h"
#include "scene/scene.h"

namespace tripla::bench {

/// RTC_BUILD_QUALITY_LOW / MEDIUM / HIGH, set on the geometry and the scene.
enum class EmbreeQuality { low, medium, high };

class EmbreeTracer {
public:
    explicit EmbreeTracer(const std::vector<Triangle>& triangles, EmbreeQuality quality = EmbreeQuality::medium);
    /// The scene's instances as Embree instances (scene/instances.h); hits report
    /// Scene::triangles indices.
    explicit EmbreeTracer(const Scene& scene, EmbreeQuality quality = EmbreeQuality::medium);
    ~EmbreeTracer();
    EmbreeTracer(const EmbreeTracer&) = delete;
    EmbreeTracer& operator=(const EmbreeTracer&) = delete;

    double build_ms() const noexcept { return build_ms_; }
    /// What Embree's memory monitor counts as held after the build.
    std::size_t bytes() const noexcept;
    /// rtcIntersect1 (closest) or rtcOccluded1 (occluded records) for rays [begin, end).
    void intersect(const std::vector<Ray>& rays, std::size_t begin, std::size_t end,
                   std::vector<HitRecord>& hits) const;
    void occluded(const std::vector<Ray>& rays, std::size_t begin, std::size_t end,
                  std::vector<HitRecord>& hits) const;
    /// rtcIntersect1M / rtcOccluded1M over chunks of `chunk` rays (an RTCRayHit / RTCRay array
    /// filled per chunk), with RTC_INTERSECT_CONTEXT_FLAG_COHERENT or _INCOHERENT.
    void intersect_1m(const std::vector<Ray>& rays, std::size_t begin, std::size_t end,
                      std::vector<HitRecord>& hits, bool coherent, std::size_t chunk) const;
    void occluded_1m(const std::vector<Ray>& rays, std::size_t begin, std::size_t end,
                     std::vector<HitRecord>& hits, bool coherent, std::size_t chunk) const;
    /// rtcIntersect8 / rtcOccluded8 on packets of 8 consecutive rays (the last one masked
    /// by its valid lanes), with RTC_INTERSECT_CONTEXT_FLAG_COHERENT.
    void intersect_8(const std::vector<Ray>& rays, std::size_t begin, std::size_t end,
                     std::vector<HitRecord>& hits) const;
    void occluded_8(const std::vector<Ray>& rays, std::size_t begin, std::size_t end,
                    std::vector<HitRecord>& hits) const;
    /// Whether this Embree build has ray streams and native 8-ray packets.
    bool has_streams() const noexcept;
    bool has_packets8() const noexcept;
    static const char* version();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    double build_ms_ = 0.0;
};

}  // namespace tripla::bench
