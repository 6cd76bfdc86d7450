#include "embree_topology.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace tripla::bench {
namespace {

/// Embree's builder hands back whatever the callbacks allocate; these two records are the
/// tree until it is laid out as WideNode<8>s (both start with `leaf` to tell them apart).
struct BuildNode {
    bool leaf;
    unsigned count;
    void* child[8];
    RTCBounds bounds[8];
};
struct BuildLeaf {
    bool leaf;
    unsigned count;
    std::uint32_t slot[8];
};

[[noreturn]] void fail(const char* what) {
    std::fprintf(stderr, "embree topology: %s\n", what);
    std::abort();
}

struct Context {
    const Bvh& bvh;
    const std::vector<Triangle>& triangles;
};

void* create_node(RTCThreadLocalAllocator alloc, unsigned int count, void*) {
    // maxBranchingFactor and maxLeafSize are 8, so these cannot fire; an exception must not
    // cross Embree's C frames, hence abort.
    if (count > 8) fail("more than 8 children");
    auto* n = static_cast<BuildNode*>(rtcThreadLocalAlloc(alloc, sizeof(BuildNode), 16));
    n->leaf = false;
    n->count = count;
    return n;
}
void set_children(void* node, void** children, unsigned int count, void*) {
    auto* n = static_cast<BuildNode*>(node);
    for (unsigned i = 0; i < count; ++i) n->child[i] = children[i];
}
void set_bounds(void* node, const RTCBounds** bounds, unsigned int count, void*) {
    auto* n = static_cast<BuildNode*>(node);
    for (unsigned i = 0; i < count; ++i) n->bounds[i] = *bounds[i];
}
void* create_leaf(RTCThreadLocalAllocator alloc, const RTCBuildPrimitive* prims, size_t count, void*) {
    if (count > 8) fail("a leaf of more than 8 primitives");
    auto* l = static_cast<BuildLeaf*>(rtcThreadLocalAlloc(alloc, sizeof(BuildLeaf), 16));
    l->leaf = true;
    l->count = static_cast<unsigned>(count);
    for (size_t i = 0; i < count; ++i) l->slot[i] = prims[i].primID;
    return l;
}

/// The boxes of the parts of the primitive's triangle on either side of the plane
/// x[dim] = pos, each cut to the primitive's box. The edge crossings are computed in double
/// and widened by one float ulp each way, so that rounding never leaves a part of the
/// triangle outside its box (the validation would see the missed hit).
void split_primitive(const RTCBuildPrimitive* prim, unsigned int dim, float pos,
                     RTCBounds* left, RTCBounds* right, void* user) {
    const auto& ctx = *static_cast<const Context*>(user);
    const Triangle& t = ctx.triangles[ctx.bvh.tri_ids[prim->primID]];
    const Vec3f v[3] = {t.v0, t.v1, t.v2};
    constexpr float inf = std::numeric_limits<float>::infinity();
    float lo[2][3] = {{inf, inf, inf}, {inf, inf, inf}};
    float hi[2][3] = {{-inf, -inf, -inf}, {-inf, -inf, -inf}};
    const auto add = [&](int side, const float p[3]) {
        for (int a = 0; a < 3; ++a) {
            lo[side][a] = std::min(lo[side][a], p[a]);
            hi[side][a] = std::max(hi[side][a], p[a]);
        }
    };
    for (int i = 0; i < 3; ++i) {
        const Vec3f a = v[i], b = v[(i + 1) % 3];
        const float pa[3] = {a.x, a.y, a.z}, pb[3] = {b.x, b.y, b.z};
        if (pa[dim] <= pos) add(0, pa);
        if (pa[dim] >= pos) add(1, pa);
        if ((pa[dim] < pos && pb[dim] > pos) || (pa[dim] > pos && pb[dim] < pos)) {
            const auto d = [](float f) { return static_cast<double>(f); };
            const double s = (d(pos) - d(pa[dim])) / (d(pb[dim]) - d(pa[dim]));
            float down[3], up[3];
            for (int c = 0; c < 3; ++c) {
                const auto x = static_cast<float>(d(pa[c]) + s * (d(pb[c]) - d(pa[c])));
                down[c] = std::nextafter(x, -inf);
                up[c] = std::nextafter(x, inf);
            }
            down[dim] = up[dim] = pos;
            for (int side = 0; side < 2; ++side) {
                add(side, down);
                add(side, up);
            }
        }
    }
    const float plo[3] = {prim->lower_x, prim->lower_y, prim->lower_z};
    const float phi[3] = {prim->upper_x, prim->upper_y, prim->upper_z};
    hi[0][dim] = std::min(hi[0][dim], pos);
    lo[1][dim] = std::max(lo[1][dim], pos);
    RTCBounds* out[2] = {left, right};
    for (int side = 0; side < 2; ++side) {
        out[side]->lower_x = std::max(lo[side][0], plo[0]);
        out[side]->lower_y = std::max(lo[side][1], plo[1]);
        out[side]->lower_z = std::max(lo[side][2], plo[2]);
        out[side]->upper_x = std::min(hi[side][0], phi[0]);
        out[side]->upper_y = std::min(hi[side][1], phi[1]);
        out[side]->upper_z = std::min(hi[side][2], phi[2]);
    }
}

/// Lays the built tree out as collapse_wide does: a node's inner children take consecutive
/// wide nodes and its leaves consecutive packs, in child order, then the subtrees follow.
class Layout {
public:
    explicit Layout(WideBvh<8>& wide) : wide_(wide) {}

    std::size_t references = 0;

    void root(const void* tree, const RTCBounds& root_bounds) {
        wide_.nodes.emplace_back();
        clear(0);
        if (static_cast<const BuildLeaf*>(tree)->leaf) {
            set_child(0, 0, root_bounds, emit_leaf(static_cast<const BuildLeaf*>(tree)), 1);
            return;
        }
        node(static_cast<const BuildNode*>(tree), 0);
    }

private:
    WideBvh<8>& wide_;

    void clear(std::size_t w) { wide_.nodes[w].clear(); }
    void set_child(std::size_t w, unsigned i, const RTCBounds& b, std::uint32_t child, std::uint32_t packs) {
        wide_.nodes[w].set_child(static_cast<int>(i), Vec3f{b.lower_x, b.lower_y, b.lower_z},
                                 Vec3f{b.upper_x, b.upper_y, b.upper_z}, child, packs);
    }
    std::uint32_t emit_leaf(const BuildLeaf* leaf) {
        const auto pack = static_cast<std::uint32_t>(wide_.lane_slots.size() / 8);
        for (unsigned i = 0; i < 8; ++i)
            wide_.lane_slots.push_back(i < leaf->count ? leaf->slot[i] : WideBvh<8>::no_slot);
        references += leaf->count;
        return pack;
    }
    void node(const BuildNode* n, std::size_t w) {
        std::size_t inner[8];
        unsigned inner_count = 0;
        for (unsigned i = 0; i < n->count; ++i) {
            const auto* leaf = static_cast<const BuildLeaf*>(n->child[i]);
            if (leaf->leaf) {
                set_child(w, i, n->bounds[i], emit_leaf(leaf), 1);
            } else {
                inner[inner_count++] = i;
                const std::size_t c = wide_.nodes.size();
                wide_.nodes.emplace_back();
                clear(c);
                set_child(w, i, n->bounds[i], static_cast<std::uint32_t>(c), 0);
            }
        }
        for (unsigned k = 0; k < inner_count; ++k) {
            const unsigned i = inner[k];
            node(static_cast<const BuildNode*>(n->child[i]), wide_.nodes[w].child[i]);
        }
    }
};

}  // namespace

EmbreeTopology embree_wide8(const Bvh& bvh, const std::vector<Triangle>& triangles,
                            const EmbreeTopologyOptions& options) {
    EmbreeTopology out;
    if (bvh.tri_ids.empty()) return out;
    const std::size_t n = bvh.tri_ids.size();
    // Spatial splits need room for the split references: Embree's own scenes allow 2x.
    std::vector<RTCBuildPrimitive> prims(options.spatial_splits ? 2 * n : n);
    RTCBounds root{std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity(),
                   std::numeric_limits<float>::infinity(), 0.0f,
                   -std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
                   -std::numeric_limits<float>::infinity(), 0.0f};
    for (std::size_t s = 0; s < n; ++s) {
        const Triangle& t = triangles[bvh.tri_ids[s]];
        RTCBuildPrimitive& p = prims[s];
        p.lower_x = std::min({t.v0.x, t.v1.x, t.v2.x});
        p.lower_y = std::min({t.v0.y, t.v1.y, t.v2.y});
        p.lower_z = std::min({t.v0.z, t.v1.z, t.v2.z});
        p.upper_x = std::max({t.v0.x, t.v1.x, t.v2.x});
        p.upper_y = std::max({t.v0.y, t.v1.y, t.v2.y});
        p.upper_z = std::max({t.v0.z, t.v1.z, t.v2.z});
        p.geomID = 0;
        p.primID = static_cast<unsigned>(s);
        root.lower_x = std::min(root.lower_x, p.lower_x);
        root.lower_y = std::min(root.lower_y, p.lower_y);
        root.lower_z = std::min(root.lower_z, p.lower_z);
        root.upper_x = std::max(root.upper_x, p.upper_x);
        root.upper_y = std::max(root.upper_y, p.upper_y);
        root.upper_z = std::max(root.upper_z, p.upper_z);
    }
    Context ctx{bvh, triangles};
    RTCDevice device = rtcNewDevice(nullptr);
    if (!device) throw std::runtime_error("embree: rtcNewDevice failed");
    RTCBVH handle = rtcNewBVH(device);
    RTCBuildArguments args = rtcDefaultBuildArguments();
    args.buildQuality = options.spatial_splits ? RTC_BUILD_QUALITY_HIGH : RTC_BUILD_QUALITY_MEDIUM;
    args.maxBranchingFactor = 8;
    args.maxDepth = 64;
    args.sahBlockSize = options.block;
    args.minLeafSize = 1;
    args.maxLeafSize = 8;
    args.traversalCost = options.traversal_cost;
    args.intersectionCost = options.intersection_cost;
    args.bvh = handle;
    args.primitives = prims.data();
    args.primitiveCount = n;
    args.primitiveArrayCapacity = prims.size();
    args.createNode = create_node;
    args.setNodeChildren = set_children;
    args.setNodeBounds = set_bounds;
    args.createLeaf = create_leaf;
    args.splitPrimitive = options.spatial_splits ? split_primitive : nullptr;
    args.userPtr = &ctx;
    const auto start = std::chrono::steady_clock::now();
    void* tree = rtcBuildBVH(&args);
    out.build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    const RTCError error = rtcGetDeviceError(device);
    if (!tree || error != RTC_ERROR_NONE) {
        rtcReleaseBVH(handle);
        rtcReleaseDevice(device);
        throw std::runtime_error("embree: rtcBuildBVH failed (error " + std::to_string(error) + ")");
    }
    Layout layout(out.wide);
    layout.root(tree, root);
    out.references = layout.references;
    rtcReleaseBVH(handle);
    rtcReleaseDevice(device);
    return out;
}

}  // namespace tripla::bench
