#include "scene/scene_summary.h"

#include <sys/resource.h>

#include <cstdio>

#include "io/message_text.h"

namespace tripla {

namespace {

template <class V>
std::size_t vector_bytes(const V& v) noexcept {
    return v.capacity() * sizeof(typename V::value_type);
}

std::string format(const char* fmt, auto... args) {
    char buf[512];
    std::snprintf(buf, sizeof buf, fmt, args...);
    return buf;
}

const char* light_type(PunctualLight::Type t) {
    switch (t) {
        case PunctualLight::Type::point:
            return "point";
        case PunctualLight::Type::spot:
            return "spot";
        case PunctualLight::Type::directional:
            return "directional";
    }
    return "?";
}

}  // namespace

std::size_t scene_bytes(const Scene& s) noexcept {
    std::size_t b = sizeof(Scene) + vector_bytes(s.triangles) + vector_bytes(s.triangle_material) +
                    vector_bytes(s.raysmd_prim_id) + vector_bytes(s.triangle_vertices) +
                    vector_bytes(s.vertex_normal) + vector_bytes(s.vertex_uv) +
                    vector_bytes(s.vertex_tangent) +
                    vector_bytes(s.materials) + vector_bytes(s.textures) +
                    vector_bytes(s.lights) + vector_bytes(s.emissive_triangles) +
                    vector_bytes(s.cameras) + vector_bytes(s.prototypes) + vector_bytes(s.instances);
    for (const Texture& t : s.textures) b += vector_bytes(t.texels);
    for (const auto& set : s.extra_uv_sets) b += vector_bytes(set);
    return b + vector_bytes(s.extra_uv_sets) + vector_bytes(s.vertex_color);
}

MeshBytesPerTriangle mesh_bytes_per_triangle(const Scene& s) noexcept {
    MeshBytesPerTriangle b;
    if (s.triangles.empty()) return b;
    const auto per = [&](std::size_t bytes) { return static_cast<double>(bytes) / static_cast<double>(s.triangles.size()); };
    b.triangle = per(s.triangles.size() * (sizeof(Triangle) + 2 * sizeof(std::uint32_t) + sizeof(TriangleVertices)));
    b.normals = per(s.vertex_normal.size() * sizeof(Vec3f));
    std::size_t uv = s.vertex_uv.size();
    for (const auto& set : s.extra_uv_sets) uv += set.size();
    b.uvs = per(uv * sizeof(TexCoord));
    b.colours = per(s.vertex_color.size() * sizeof(Rgba));
    b.tangents = per(s.vertex_tangent.size() * sizeof(VertexTangent));
    return b;
}

std::size_t peak_rss_bytes() noexcept {
    rusage u{};
    if (getrusage(RUSAGE_SELF, &u) != 0) return 0;
    return static_cast<std::size_t>(u.ru_maxrss) * 1024;  // Linux reports KiB
}

std::string scene_summary(const Scene& s, double load_ms) {
    std::string out;
    out += "scene:      " + printable(s.source.string(), 4096) + "\n";
    out += format("triangles:  %zu (%zu degenerate, %zu from strips/fans)\n", s.triangles.size(),
                  s.degenerate_triangles, s.strip_fan_triangles);
    out += format("meshes:     %zu in %zu instances (%zu point/line primitives skipped)\n",
                  s.mesh_count, s.instance_count, s.skipped_primitives);
    if (!s.instances.empty())
        out += format("instancing: %zu meshes stored once, drawn by %zu nodes: %zu unique triangles trace as %llu\n",
                      s.prototypes.size(), s.instances.size(), s.triangles.size(),
                      static_cast<unsigned long long>(s.drawn_triangle_count));
    std::string stored = "normals";
    std::string sets;
    if (!s.vertex_uv.empty()) sets += "0";
    for (std::size_t k = 0; k < s.extra_uv_sets.size(); ++k)
        if (!s.extra_uv_sets[k].empty()) sets += (sets.empty() ? "" : ",") + std::to_string(k + 1);
    if (!sets.empty()) stored += ", uvs TEXCOORD_" + sets;
    if (!s.vertex_color.empty()) stored += ", colours COLOR_0";
    if (!s.vertex_tangent.empty()) stored += ", tangents";
    out += format("vertices:   %zu (%s)\n", s.vertex_normal.size(), stored.c_str());
    const MeshBytesPerTriangle per = mesh_bytes_per_triangle(s);
    out += format("per tri:    %.1f B (triangle %.0f, normals %.1f, uvs %.1f, colours %.1f, tangents %.1f)\n",
                  per.total(), per.triangle, per.normals, per.uvs, per.colours, per.tangents);
    out += format("materials:  %zu\n", s.materials.size());
    out += format("shading:    %s\n", std::string(shading_convention_name(s.shading)).c_str());
    std::size_t texels = 0;
    for (const Texture& t : s.textures) texels += t.texels.size();
    out += format("textures:   %zu (%zu texels)\n", s.textures.size(), texels);
    out += format("lights:     %zu emissive triangles, %zu punctual%s%s\n",
                  s.emissive_triangles.size(), s.lights.size(),
                  s.lights.empty() ? "" : ", --light-units ",
                  s.lights.empty() ? "" : std::string(light_units_name(s.light_units)).c_str());
    for (const PunctualLight& l : s.lights) {
        const bool sun = l.type == PunctualLight::Type::directional;
        out += format("  %-11s %s at (%g, %g, %g), intensity %g %s = %g %s\n", light_type(l.type),
                      printable(l.name).c_str(), l.position.x, l.position.y, l.position.z, l.file_intensity,
                      std::string(file_intensity_unit(s.light_units, l.type)).c_str(),
                      static_cast<double>(l.intensity), sun ? "W/m2" : "W/sr");
    }
    out += format("cameras:    %zu\n", s.cameras.size());
    for (std::size_t i = 0; i < s.cameras.size(); ++i) {
        const Camera& c = s.cameras[i];
        const Vec3d eye = camera_eye(c);
        if (c.type == Camera::Type::perspective)
            out += format("  [%zu] perspective '%s' eye (%g, %g, %g) yfov %g rad\n", i,
                          printable(c.name).c_str(), eye.x, eye.y, eye.z, c.yfov);
        else
            out += format("  [%zu] orthographic '%s' eye (%g, %g, %g) xmag %g ymag %g\n", i,
                          printable(c.name).c_str(), eye.x, eye.y, eye.z, c.xmag, c.ymag);
    }
    const Vec3f lo = s.bounds.lo, hi = s.bounds.hi;
    out += format("bounds:     (%g, %g, %g) .. (%g, %g, %g)\n", static_cast<double>(lo.x),
                  static_cast<double>(lo.y), static_cast<double>(lo.z), static_cast<double>(hi.x),
                  static_cast<double>(hi.y), static_cast<double>(hi.z));
    out += format("load:       %.1f ms\n", load_ms);
    out += format("memory:     %.2f MiB scene data, %.1f MiB peak RSS\n",
                  static_cast<double>(scene_bytes(s)) / (1 << 20),
                  static_cast<double>(peak_rss_bytes()) / (1 << 20));
    for (const std::string& w : s.warnings) out += "warning:    " + one_line(w, 400, 200) + "\n";
    return out;
}

}  // namespace tripla
