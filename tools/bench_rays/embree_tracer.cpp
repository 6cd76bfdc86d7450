#include "embree_tracer.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <stdexcept>
#include <vector>

#include "io/elapsed.h"

namespace tripla::bench {

struct EmbreeTracer::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    std::vector<RTCScene> prototypes;  ///< one scene per instanced prototype
    /// Per geometry of the top scene (geomID, or instID[0] for an instance's hit): the index
    /// of its first triangle in the tripla Scene, so that a hit reports the Scene's triangle.
    std::vector<unsigned> first_triangle;
    /// Bytes Embree holds (its memory monitor: BVHs, its copies of the transforms, and the
    /// vertex and index buffers it allocated for us), updated from any thread.
    std::atomic<std::int64_t> bytes{0};

    /// A closest-hit query's result (one lane's fields, from an RTCRayHit or a packet) as a
    /// HitRecord: a miss, or the tripla Scene's triangle (the first triangle of the top-level
    /// geometry or of the instance's prototype, plus primID) with Embree's t, u, v.
    HitRecord closest(float tfar, unsigned geom_id, unsigned inst_id, unsigned prim_id, float u,
                      float v) const noexcept {
        if (geom_id == RTC_INVALID_GEOMETRY_ID) return HitRecord{};
        const unsigned top = inst_id != RTC_INVALID_GEOMETRY_ID ? inst_id : geom_id;
        return HitRecord{tfar, first_triangle[top] + prim_id, u, v};
    }
    HitRecord closest(const RTCRayHit& rh) const noexcept {
        return closest(rh.ray.tfar, rh.hit.geomID, rh.hit.instID[0], rh.hit.primID, rh.hit.u, rh.hit.v);
    }
};

namespace {

RTCBuildQuality rtc_quality_of(EmbreeQuality quality) {
    return quality == EmbreeQuality::low    ? RTC_BUILD_QUALITY_LOW
           : quality == EmbreeQuality::high ? RTC_BUILD_QUALITY_HIGH
                                            : RTC_BUILD_QUALITY_MEDIUM;
}

/// One triangle geometry of `triangles` (their vertices in order, primID = index) attached
/// to `scene`; returns its geomID.
unsigned attach_triangles(RTCDevice device, RTCScene scene, std::span<const Triangle> triangles,
                          RTCBuildQuality quality) {
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryBuildQuality(geom, quality);
    const std::size_t n = triangles.size();
    // Embree pads buffers it allocates itself, as its 16-byte vertex loads require.
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3 * n));
    auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), n));
    std::memcpy(vertices, triangles.data(), n * sizeof(Triangle));
    for (std::size_t i = 0; i < 3 * n; ++i) indices[i] = static_cast<unsigned>(i);
    rtcCommitGeometry(geom);
    const unsigned id = rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    return id;
}

bool count_bytes(void* bytes, ssize_t delta, bool /*post*/) {
    static_cast<std::atomic<std::int64_t>*>(bytes)->fetch_add(delta, std::memory_order_relaxed);
    return true;  // never refuse an allocation
}

RTCDevice new_device(std::atomic<std::int64_t>& bytes) {
    RTCDevice device = rtcNewDevice(nullptr);
    if (!device) throw std::runtime_error("embree: rtcNewDevice failed");
    rtcSetDeviceMemoryMonitorFunction(device, count_bytes, &bytes);
    return device;
}

/// The ray as Embree reads it: time 0, every mask bit, no flags.
void fill_ray(const Ray& r, RTCRay& ray) {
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
}

/// A closest-hit query's hit before the call: Embree writes it only where it finds one.
void clear_hit(RTCHit& hit) {
    hit.geomID = RTC_INVALID_GEOMETRY_ID;
    hit.primID = RTC_INVALID_GEOMETRY_ID;
    hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

/// An occlusion query's result: Embree marks an occluded ray by setting tfar to -inf.
HitRecord occlusion_of(float tfar) {
    return tfar == -std::numeric_limits<float>::infinity() ? HitRecord::occluded() : HitRecord{};
}

}  // namespace

EmbreeTracer::EmbreeTracer(const std::vector<Triangle>& triangles, EmbreeQuality quality) : impl_(new Impl) {
    const RTCBuildQuality rtc_quality = rtc_quality_of(quality);
    const auto start = std::chrono::steady_clock::now();
    impl_->device = new_device(impl_->bytes);
    impl_->scene = rtcNewScene(impl_->device);
    rtcSetSceneBuildQuality(impl_->scene, rtc_quality);
    attach_triangles(impl_->device, impl_->scene, triangles, rtc_quality);
    impl_->first_triangle = {0};
    rtcCommitScene(impl_->scene);
    build_ms_ = ms_since(start);
}

EmbreeTracer::EmbreeTracer(const Scene& scene, EmbreeQuality quality) : impl_(new Impl) {
    const RTCBuildQuality rtc_quality = rtc_quality_of(quality);
    const auto start = std::chrono::steady_clock::now();
    impl_->device = new_device(impl_->bytes);
    impl_->scene = rtcNewScene(impl_->device);
    rtcSetSceneBuildQuality(impl_->scene, rtc_quality);
    const std::span<const Triangle> all(scene.triangles);
    const std::uint32_t world = world_triangle_count(scene);
    const auto record = [&](unsigned geom_id, unsigned first) {
        if (impl_->first_triangle.size() <= geom_id) impl_->first_triangle.resize(geom_id + 1, 0);
        impl_->first_triangle[geom_id] = first;
    };
    if (world > 0) record(attach_triangles(impl_->device, impl_->scene, all.first(world), rtc_quality), 0);
    for (const MeshPrototype& p : scene.prototypes) {
        RTCScene proto = rtcNewScene(impl_->device);
        rtcSetSceneBuildQuality(proto, rtc_quality);
        attach_triangles(impl_->device, proto, all.subspan(p.first_triangle, p.triangle_count), rtc_quality);
        rtcCommitScene(proto);
        impl_->prototypes.push_back(proto);
    }
    for (const MeshInstance& inst : scene.instances) {
        RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_INSTANCE);
        rtcSetGeometryInstancedScene(geom, impl_->prototypes[inst.prototype]);
        // The same float 3x4 tripla traces with; Embree inverts it itself.
        rtcSetGeometryTransform(geom, 0, RTC_FORMAT_FLOAT3X4_ROW_MAJOR, &inst.world_from_object.m[0][0]);
        rtcCommitGeometry(geom);
        record(rtcAttachGeometry(impl_->scene, geom), scene.prototypes[inst.prototype].first_triangle);
        rtcReleaseGeometry(geom);
    }
    rtcCommitScene(impl_->scene);
    build_ms_ = ms_since(start);
}

EmbreeTracer::~EmbreeTracer() {
    if (impl_->scene) rtcReleaseScene(impl_->scene);
    for (RTCScene p : impl_->prototypes) rtcReleaseScene(p);
    if (impl_->device) rtcReleaseDevice(impl_->device);
}

std::size_t EmbreeTracer::bytes() const noexcept {
    return static_cast<std::size_t>(std::max<std::int64_t>(0, impl_->bytes.load()));
}

const char* EmbreeTracer::version() { return RTC_VERSION_STRING; }

void EmbreeTracer::intersect(const std::vector<Ray>& rays, std::size_t begin, std::size_t end,
                             std::vector<HitRecord>& hits) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    for (std::size_t i = begin; i < end; ++i) {
        RTCRayHit rh;
        fill_ray(rays[i], rh.ray);
        clear_hit(rh.hit);
        rtcIntersect1(impl_->scene, &context, &rh);
        hits[i] = impl_->closest(rh);
    }
}

void EmbreeTracer::occluded(const std::vector<Ray>& rays, std::size_t begin, std::size_t end,
                            std::vector<HitRecord>& hits) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    for (std::size_t i = begin; i < end; ++i) {
        RTCRay ray;
        fill_ray(rays[i], ray);
        rtcOccluded1(impl_->scene, &context, &ray);
        hits[i] = occlusion_of(ray.tfar);
    }
}

namespace {

RTCIntersectContext context_with(bool coherent) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    return context;
}

/// The 8-ray SoA form of rays [b, b + n), n <= 8; lanes past n are filled but not valid.
template <class Packet>
void fill_packet(const std::vector<Ray>& rays, std::size_t b, std::size_t n, Packet& p, int* valid) {
    for (std::size_t j = 0; j < 8; ++j) {
        const Ray& r = rays[b + std::min(j, n - 1)];
        p.org_x[j] = r.o.x;
        p.org_y[j] = r.o.y;
        p.org_z[j] = r.o.z;
        p.tnear[j] = r.t_min;
        p.dir_x[j] = r.d.x;
        p.dir_y[j] = r.d.y;
        p.dir_z[j] = r.d.z;
        p.time[j] = 0.0f;
        p.tfar[j] = r.t_max;
        p.mask[j] = 0xFFFFFFFFu;
        p.id[j] = 0;
        p.flags[j] = 0;
        valid[j] = j < n ? -1 : 0;
    }
}

}  // namespace

bool EmbreeTracer::has_streams() const noexcept {
    return rtcGetDeviceProperty(impl_->device, RTC_DEVICE_PROPERTY_RAY_STREAM_SUPPORTED) != 0;
}

bool EmbreeTracer::has_packets8() const noexcept {
    return rtcGetDeviceProperty(impl_->device, RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED) != 0;
}

void EmbreeTracer::intersect_1m(const std::vector<Ray>& rays, std::size_t begin, std::size_t end,
                                std::vector<HitRecord>& hits, bool coherent, std::size_t chunk) const {
    RTCIntersectContext context = context_with(coherent);
    std::vector<RTCRayHit> batch(chunk);
    for (std::size_t b = begin; b < end; b += chunk) {
        const std::size_t n = std::min(chunk, end - b);
        for (std::size_t j = 0; j < n; ++j) {
            fill_ray(rays[b + j], batch[j].ray);
            clear_hit(batch[j].hit);
        }
        rtcIntersect1M(impl_->scene, &context, batch.data(), static_cast<unsigned>(n), sizeof(RTCRayHit));
        for (std::size_t j = 0; j < n; ++j) hits[b + j] = impl_->closest(batch[j]);
    }
}

void EmbreeTracer::occluded_1m(const std::vector<Ray>& rays, std::size_t begin, std::size_t end,
                               std::vector<HitRecord>& hits, bool coherent, std::size_t chunk) const {
    RTCIntersectContext context = context_with(coherent);
    std::vector<RTCRay> batch(chunk);
    for (std::size_t b = begin; b < end; b += chunk) {
        const std::size_t n = std::min(chunk, end - b);
        for (std::size_t j = 0; j < n; ++j) fill_ray(rays[b + j], batch[j]);
        rtcOccluded1M(impl_->scene, &context, batch.data(), static_cast<unsigned>(n), sizeof(RTCRay));
        for (std::size_t j = 0; j < n; ++j) hits[b + j] = occlusion_of(batch[j].tfar);
    }
}

void EmbreeTracer::intersect_8(const std::vector<Ray>& rays, std::size_t begin, std::size_t end,
                               std::vector<HitRecord>& hits) const {
    RTCIntersectContext context = context_with(true);
    alignas(32) RTCRayHit8 p;
    alignas(32) int valid[8];
    for (std::size_t b = begin; b < end; b += 8) {
        const std::size_t n = std::min<std::size_t>(8, end - b);
        fill_packet(rays, b, n, p.ray, valid);
        for (int j = 0; j < 8; ++j) {
            p.hit.geomID[j] = RTC_INVALID_GEOMETRY_ID;
            p.hit.primID[j] = RTC_INVALID_GEOMETRY_ID;
            p.hit.instID[0][j] = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect8(valid, impl_->scene, &context, &p);
        for (std::size_t j = 0; j < n; ++j)
            hits[b + j] = impl_->closest(p.ray.tfar[j], p.hit.geomID[j], p.hit.instID[0][j], p.hit.primID[j],
                                         p.hit.u[j], p.hit.v[j]);
    }
}

void EmbreeTracer::occluded_8(const std::vector<Ray>& rays, std::size_t begin, std::size_t end,
                              std::vector<HitRecord>& hits) const {
    RTCIntersectContext context = context_with(true);
    alignas(32) RTCRay8 p;
    alignas(32) int valid[8];
    for (std::size_t b = begin; b < end; b += 8) {
        const std::size_t n = std::min<std::size_t>(8, end - b);
        fill_packet(rays, b, n, p, valid);
        rtcOccluded8(valid, impl_->scene, &context, &p);
        for (std::size_t j = 0; j < n; ++j) hits[b + j] = occlusion_of(p.tfar[j]);
    }
}

}  // namespace tripla::bench
