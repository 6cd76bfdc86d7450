// glTF nodes: the walk of one scene's node graph, which gives each node its world matrix
// and lists the meshes to draw, and what nodes carry besides meshes: cameras (glTF 2.0 spec
// 3.10) and KHR_lights_punctual lights, placed with the node's world matrix.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "scene/gltf_context.h"

namespace tripla::detail {

namespace {

// A camera's rays start at its eye and point along its transformed axes, in float: the eye
// must be finite as a float, and the three axes must be finite, non-zero and independent
// (determinant != 0), else every ray is NaN or zero and the image silently black. Scale
// [0,0,0], rotation [0,0,0,0], an all-zero matrix or a translation of 1e300 all fail here.
void check_camera_transform(const Mat4d& m, const std::string& node) {
    const auto camera_fail = [&](const std::string& why) {
        fail(node + ": the camera's world transform is degenerate: " + why);
    };
    for (int r = 0; r < 3; ++r)
        if (!std::isfinite(static_cast<float>(m(r, 3))))
            camera_fail("its position " + number_text(m(r, 3)) +
                        " does not fit in a float");
    for (int c = 0; c < 3; ++c) {
        const double len = length(Vec3d{m(0, c), m(1, c), m(2, c)});
        if (!(len > 0) || !std::isfinite(static_cast<float>(len)))
            camera_fail("axis " + std::to_string(c) + " has length " + number_text(len));
    }
    const double det = determinant3(m);
    if (!(std::abs(det) > 0) || !std::isfinite(det))
        camera_fail("its 3x3 part has determinant " + number_text(det));
}

// Local transform of a node: `matrix` when present, else T·R·S.
Mat4d local_transform(const tinygltf::Node& n, int index) {
    const auto finite = [](const std::vector<double>& v) {
        return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
    };
    const std::string what = "node " + std::to_string(index) + ": ";
    if (!n.matrix.empty()) {
        if (n.matrix.size() != 16 || !finite(n.matrix))
            fail(what + "matrix must be 16 finite numbers");
        std::array<double, 16> m{};
        std::copy(n.matrix.begin(), n.matrix.end(), m.begin());
        return Mat4d::from_column_major(m);
    }
    Mat4d t, r, s;
    if (!n.translation.empty()) {
        if (n.translation.size() != 3 || !finite(n.translation))
            fail(what + "translation must be 3 finite numbers");
        t = translation({n.translation[0], n.translation[1], n.translation[2]});
    }
    if (!n.rotation.empty()) {
        if (n.rotation.size() != 4 || !finite(n.rotation))
            fail(what + "rotation must be 4 finite numbers");
        // rotation() treats a zero quaternion as no rotation; glTF requires a unit one, and
        // [0, 0, 0, 0] is what a broken exporter writes, so it is an error, not identity.
        if (n.rotation[0] == 0 && n.rotation[1] == 0 && n.rotation[2] == 0 && n.rotation[3] == 0)
            fail(what + "rotation [0, 0, 0, 0] is not a unit quaternion; the node's "
                        "transform is degenerate");
        r = rotation(n.rotation[0], n.rotation[1], n.rotation[2], n.rotation[3]);
    }
    if (!n.scale.empty()) {
        if (n.scale.size() != 3 || !finite(n.scale))
            fail(what + "scale must be 3 finite numbers");
        s = scaling({n.scale[0], n.scale[1], n.scale[2]});
    }
    return compose(t, compose(r, s));
}

}  // namespace

void GltfContext::add_camera(int camera, const Mat4d& world_from_camera,
                             const std::string& what) {
    if (camera < 0 || static_cast<std::size_t>(camera) >= model.cameras.size())
        fail(what + " refers to camera " + std::to_string(camera) + ", but the file has " +
             std::to_string(model.cameras.size()) + " cameras");
    const tinygltf::Camera& gc = model.cameras[static_cast<std::size_t>(camera)];
    const std::string cwhat = "camera " + std::to_string(camera);
    const auto finite = [](double x) { return std::isfinite(x); };
    check_camera_transform(world_from_camera, what);
    Camera c;
    c.name = gc.name;
    c.world_from_camera = world_from_camera;
    if (gc.type == "perspective") {
        const tinygltf::PerspectiveCamera& p = gc.perspective;
        if (!finite(p.yfov) || p.yfov <= 0 || p.yfov >= std::numbers::pi)
            fail(cwhat + ": yfov " + std::to_string(p.yfov) + " is not in (0, pi)");
        if (!finite(p.znear) || p.znear <= 0)
            fail(cwhat + ": znear must be a finite number > 0");
        if (!finite(p.aspectRatio) || p.aspectRatio < 0)
            fail(cwhat + ": aspectRatio must be a finite number > 0");
        if (!finite(p.zfar) || (p.zfar != 0 && p.zfar <= p.znear))
            fail(cwhat + ": zfar must be greater than znear");
        c.type = Camera::Type::perspective;
        c.yfov = p.yfov;
        c.aspect_ratio = p.aspectRatio;
        c.znear = p.znear;
        c.zfar = p.zfar;
    } else if (gc.type == "orthographic") {
        const tinygltf::OrthographicCamera& o = gc.orthographic;
        if (!finite(o.xmag) || !finite(o.ymag) || o.xmag == 0 || o.ymag == 0)
            fail(cwhat + ": xmag and ymag must be finite and non-zero");
        if (!finite(o.znear) || !finite(o.zfar) || o.znear < 0 || o.zfar <= o.znear)
            fail(cwhat + ": orthographic znear/zfar must satisfy 0 <= znear < zfar");
        c.type = Camera::Type::orthographic;
        c.xmag = o.xmag;
        c.ymag = o.ymag;
        c.znear = o.znear;
        c.zfar = o.zfar;
    } else {
        fail(cwhat + ": type '" + gc.type + "' is not perspective or orthographic");
    }
    scene.cameras.push_back(std::move(c));
}

void GltfContext::add_light(const tinygltf::Value& node_extension, const Mat4d& world_from_light,
                            const std::string& what) {
    const std::string ewhat = what + " KHR_lights_punctual";
    if (!node_extension.IsObject() || !node_extension.Has("light") ||
        !node_extension.Get("light").IsInt())
        fail(ewhat + ": 'light' must be an integer");
    const int li = node_extension.Get("light").GetNumberAsInt();
    if (li < 0 || static_cast<std::size_t>(li) >= model.lights.size())
        fail(ewhat + " refers to light " + std::to_string(li) + ", but the file has " +
             std::to_string(model.lights.size()) + " lights");
    const tinygltf::Light& gl = model.lights[static_cast<std::size_t>(li)];
    const std::string lwhat = "light " + std::to_string(li);
    PunctualLight l;
    l.name = gl.name;
    if (gl.type == "point") {
        l.type = PunctualLight::Type::point;
    } else if (gl.type == "spot") {
        l.type = PunctualLight::Type::spot;
    } else if (gl.type == "directional") {
        l.type = PunctualLight::Type::directional;
    } else {
        fail(lwhat + ": type '" + gl.type + "' is not point, spot or directional");
    }
    if (!gl.color.empty()) {
        if (gl.color.size() != 3) fail(lwhat + ": color must be 3 numbers");
        for (const double c : gl.color)
            if (!std::isfinite(c) || c < 0) fail(lwhat + ": color must be finite and >= 0");
        l.color = {finite_float(gl.color[0], lwhat + " color"),
                   finite_float(gl.color[1], lwhat + " color"),
                   finite_float(gl.color[2], lwhat + " color")};
    }
    if (!std::isfinite(gl.intensity) || gl.intensity < 0)
        fail(lwhat + ": intensity must be finite and >= 0");
    if (!std::isfinite(gl.range) || gl.range < 0) fail(lwhat + ": range must be finite and > 0");
    l.file_intensity = static_cast<double>(finite_float(gl.intensity, lwhat + " intensity"));
    // In W/sr or W/m² (scene/light_units.h); a scale <= 1 keeps a float-finite number finite.
    l.intensity = static_cast<float>(gl.intensity * radiometric_scale(options.light_units, l.type));
    // range 0 is tinygltf's "absent" (infinite); a range beyond float is as good as none.
    l.range = static_cast<float>(std::min(gl.range, static_cast<double>(std::numeric_limits<float>::max())));
    // The emitted radiance is color x intensity in float.
    for (const float c : {l.color.x, l.color.y, l.color.z})
        if (!std::isfinite(c * l.intensity))
            fail(lwhat + ": color x intensity (" + number_text(static_cast<double>(c)) + " x " +
                 number_text(static_cast<double>(l.intensity)) + " " +
                 (l.type == PunctualLight::Type::directional ? "W/m2" : "W/sr") +
                 ") overflows float");
    if (l.type == PunctualLight::Type::spot) {
        const double inner = gl.spot.innerConeAngle, outer = gl.spot.outerConeAngle;
        if (!(inner >= 0 && inner < outer && outer <= std::numbers::pi / 2))
            fail(lwhat + ": spot cone angles must satisfy 0 <= inner < outer <= pi/2");
        l.inner_cone_angle = static_cast<float>(inner);
        l.outer_cone_angle = static_cast<float>(outer);
    }
    l.position = transform_point(world_from_light, {0, 0, 0});
    const Vec3d d = transform_vector(world_from_light, {0, 0, -1});
    const double len = length(d);
    if (!(len > 0) || !std::isfinite(len))
        fail(what + ": the light's node transform is singular");
    l.direction = d / len;
    scene.lights.push_back(std::move(l));
}

// Depth-first, pre-order walk of one scene (shared/RAYS.md, "primID order"), with an
// explicit stack so that a deep or cyclic hierarchy in a hostile file cannot overflow the
// call stack.
void walk_scene(GltfContext& cx, int scene_index, std::vector<MeshDraw>& draws) {
    const tinygltf::Model& m = cx.model;
    const std::size_t node_count = m.nodes.size();
    std::vector<bool> visited(node_count, false);
    std::vector<bool> mesh_used(m.meshes.size(), false);
    struct Item {
        int node;
        Mat4d world_from_parent;
    };
    // Before the walk (tinygltf's nodes are counted with the document, gltf_json_check.h):
    // its stack and the draws hold up to one entry per node of a valid graph, reserved at
    // once so that they do not grow by doubling. A node listed twice fails when popped. A
    // node with EXT_mesh_gpu_instancing draws once per instance, and its few bytes of JSON
    // can name a million: those draws are counted too, over every node with a mesh (an
    // upper bound on the walked ones).
    std::uint64_t mesh_nodes = 0, gpu_draws = 0;
    for (std::size_t i = 0; i < node_count; ++i)
        if (m.nodes[i].mesh != -1) {
            ++mesh_nodes;
            gpu_draws += gpu_instance_count(cx, m.nodes[i], static_cast<int>(i));
        }
    const std::uint64_t stack_bytes = node_count * sizeof(Item);
    cx.budget->reserve(stack_bytes + mesh_nodes * sizeof(MeshDraw) + node_count / 8,
                       "the walk of " + std::to_string(node_count) + " nodes (" +
                           std::to_string(mesh_nodes) + " drawing a mesh)");
    if (gpu_draws > 0)
        cx.budget->reserve(gpu_draws * sizeof(MeshDraw),
                           std::to_string(gpu_draws) + " EXT_mesh_gpu_instancing instances (" +
                               std::to_string(sizeof(MeshDraw)) + " B each)");
    std::vector<Item> stack;
    stack.reserve(node_count);
    draws.reserve(mesh_nodes + gpu_draws);
    const auto push_children = [&](const std::vector<int>& children, const Mat4d& world,
                                   const std::string& owner) {
        for (auto it = children.rbegin(); it != children.rend(); ++it) {
            if (*it < 0 || static_cast<std::size_t>(*it) >= node_count)
                fail(owner + " refers to node " + std::to_string(*it) + ", but the file has " +
                     std::to_string(node_count) + " nodes");
            stack.push_back({*it, world});
        }
    };
    push_children(m.scenes[static_cast<std::size_t>(scene_index)].nodes, Mat4d::identity(),
                  "scene " + std::to_string(scene_index));
    while (!stack.empty()) {
        const Item item = stack.back();
        stack.pop_back();
        const auto ni = static_cast<std::size_t>(item.node);
        if (visited[ni])
            fail("node " + std::to_string(item.node) +
                 " is reached twice (a cycle, or a node with two parents)");
        visited[ni] = true;
        const tinygltf::Node& n = m.nodes[ni];
        const Mat4d world = compose(item.world_from_parent, local_transform(n, item.node));
        const std::string what = "node " + std::to_string(item.node);

        if (n.camera >= 0 || n.camera < -1) cx.add_camera(n.camera, world, what);
        if (const auto ext = n.extensions.find("KHR_lights_punctual"); ext != n.extensions.end())
            cx.add_light(ext->second, world, what);
        if (n.skin >= 0) cx.warn("skins are not supported; meshes are drawn in bind pose");
        if (n.mesh >= 0 || n.mesh < -1) {
            if (n.mesh < 0 || static_cast<std::size_t>(n.mesh) >= m.meshes.size())
                fail(what + " refers to mesh " + std::to_string(n.mesh) + ", but the file has " +
                     std::to_string(m.meshes.size()) + " meshes");
            const auto mi = static_cast<std::size_t>(n.mesh);
            if (!mesh_used[mi]) ++cx.scene.mesh_count;
            mesh_used[mi] = true;
            if (n.extensions.count("EXT_mesh_gpu_instancing") != 0) {
                const std::size_t before = draws.size();
                add_gpu_instances(cx, n, item.node, world, draws);
                cx.scene.instance_count += draws.size() - before;
            } else {
                ++cx.scene.instance_count;
                draws.push_back({n.mesh, world});
            }
        } else if (n.extensions.count("EXT_mesh_gpu_instancing") != 0) {
            cx.warn(what + " has EXT_mesh_gpu_instancing but no mesh; the extension is ignored");
        }
        push_children(n.children, world, what);
    }
    cx.budget->release(stack_bytes);
}

}  // namespace tripla::detail
