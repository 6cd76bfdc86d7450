#include "embree_tracer.h"

#include <embree3/rtcore.h>

#include <chrono>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace tripla::bench {

struct EmbreeTracer::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
};

EmbreeTracer::EmbreeTracer(const std::vector<Triangle>& triangles, EmbreeQuality quality) : impl_(new Impl) {
    const RTCBuildQuality rtc_quality = quality == EmbreeQuality::low    ? RTC_BUILD_QUALITY_LOW
                                        : quality == EmbreeQuality::high ? RTC_BUILD_QUALITY_HIGH
                                                                         : RTC_BUILD_QUALITY_MEDIUM;
    const auto start = std::chrono::steady_clock::now();
    impl_->device = rtcNewDevice(nullptr);
    if (!impl_->device) throw std::runtime_error("embree: rtcNewDevice failed");
    impl_->scene = rtcNewScene(impl_->device);
    rtcSetSceneBuildQuality(impl_->scene, rtc_quality);
    RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryBuildQuality(geom, rtc_quality);
    const std::size_t n = triangles.size();
    // Embree pads buffers it allocates itself, as its 16-byte vertex loads require.
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3 * n));
    auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), n));
    std::memcpy(vertices, triangles.data(), n * sizeof(Triangle));
    for (std::size_t i = 0; i < 3 * n; ++i) indices[i] = static_cast<unsigned>(i);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(impl_->scene, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(impl_->scene);
    build_ms_ =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

EmbreeTracer::~EmbreeTracer() {
    if (impl_->scene) rtcReleaseScene(impl_->scene);
    if (impl_->device) rtcReleaseDevice(impl_->device);
}

const char* EmbreeTracer::version() { return RTC_VERSION_STRING; }

void EmbreeTracer::intersect(const std::vector<Ray>& rays, std::size_t begin, std::size_t end,
                             std::vector<HitRecord>& hits) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    for (std::size_t i = begin; i < end; ++i) {
        const Ray& r = rays[i];
        RTCRayHit rh;
        rh.ray.org_x = r.o.x;
        rh.ray.org_y = r.o.y;
        rh.ray.org_z = r.o.z;
        rh.ray.tnear = r.t_min;
        rh.ray.dir_x = r.d.x;
        rh.ray.dir_y = r.d.y;
        rh.ray.dir_z = r.d.z;
        rh.ray.time = 0.0f;
        rh.ray.tfar = r.t_max;
        rh.ray.mask = 0xFFFFFFFFu;
        rh.ray.id = 0;
        rh.ray.flags = 0;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(impl_->scene, &context, &rh);
        hits[i] = rh.hit.geomID == RTC_INVALID_GEOMETRY_ID
                      ? HitRecord{}
                      : HitRecord{rh.ray.tfar, rh.hit.primID, rh.hit.u, rh.hit.v};
    }
}

void EmbreeTracer::occluded(const std::vector<Ray>& rays, std::size_t begin, std::size_t end,
                            std::vector<HitRecord>& hits) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    for (std::size_t i = begin; i < end; ++i) {
        const Ray& r = rays[i];
        RTCRay ray;
        ray.org_x = r.o.x;
        ray.org_y = r.o.y;
        ray.org_z = r.o.z;
        ray.tnear = r.t_min;
        ray.dir_x = r.d.x;
        ray.dir_y = r.d.y;
        ray.dir_z = r.d.z;
        ray.time = 0.0f;
        ray.tfar = r.t_max;
        ray.mask = 0xFFFFFFFFu;
        ray.id = 0;
        ray.flags = 0;
        rtcOccluded1(impl_->scene, &context, &ray);
        // Embree marks an occluded ray by setting tfar to -inf.
        hits[i] = ray.tfar == -std::numeric_limits<float>::infinity() ? HitRecord::occluded()
                                                                       : HitRecord{};
    }
}

}  // namespace tripla::bench
