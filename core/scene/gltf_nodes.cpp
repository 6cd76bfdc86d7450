// What glTF nodes carry besides meshes: cameras (glTF 2.0 spec 3.10) and KHR_lights_punctual
// lights, placed with the node's world matrix.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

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

}  // namespace tripla::detail
