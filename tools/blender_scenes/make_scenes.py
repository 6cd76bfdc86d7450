"""Builds tripla's Blender test scenes, exports them with Blender's own glTF exporter and
renders their Cycles references. Run by tools/blender_scenes/make_scenes.sh:

    blender -b --factory-startup --python-exit-code 1 -P make_scenes.py -- \
        --out scenes/blender --refs tests/regression/refs/blender [--spp 1024] [--only NAME]

Each scene is built from an empty file, exported to NAME.glb with the exporter's default
settings except "Include: Cameras" and "Include: Punctual Lights" (both off by default, and
a scene needs them), then re-imported into an empty file with the importer's defaults and
rendered by Cycles to NAME.exr (half float, linear, no view transform). The reference is
the re-import, not the original scene: it is what the glTF file means to Blender, which is
the comparison tripla's Blender tests make. docs/blender.md lists the settings and the match.

Cycles settings chosen to render what a glTF file specifies: punctual lights with radius 0
(the importer's lights default to 0.25 m spheres; KHR_lights_punctual lights are points),
sun angle 0, a 1-pixel box filter like tripla's, no clamping, no light threshold, no
glossy blur, no denoising, no adaptive sampling, max bounces = tripla's --max-depth.
"""
import argparse
import math
import os
import sys

import bpy
import numpy

# Debian 12's Blender 3.4.1 importer uses numpy.bool (gltf2_blender_mesh.py), an alias
# NumPy 1.24 removed: importing any mesh fails with AttributeError. Restore the alias.
if not hasattr(numpy, "bool"):
    numpy.bool = bool

# What the tests render (tests/regression/blender_case.cpp has the same numbers).
WIDTH, HEIGHT = 128, 96
MAX_BOUNCES = 4


def empty_file():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.resolution_x = WIDTH
    scene.render.resolution_y = HEIGHT
    scene.render.resolution_percentage = 100
    return scene


def principled(name, base=(0.8, 0.8, 0.8, 1.0), metallic=0.0, roughness=0.5):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    bsdf = mat.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = base
    bsdf.inputs["Metallic"].default_value = metallic
    bsdf.inputs["Roughness"].default_value = roughness
    return mat, bsdf


def checker_image(name, side=64, squares=8, a=(0.9, 0.9, 0.9), b=(0.1, 0.25, 0.6)):
    img = bpy.data.images.new(name, side, side, alpha=False)
    pixels = []
    cell = side // squares
    for y in range(side):
        for x in range(side):
            c = a if ((x // cell) + (y // cell)) % 2 == 0 else b
            pixels += [c[0], c[1], c[2], 1.0]
    img.pixels = pixels
    img.pack()
    return img


def add_object(mesh_op, material, **kw):
    mesh_op(**kw)
    obj = bpy.context.active_object
    obj.data.materials.append(material)
    return obj


def add_camera(location, target):
    cam = bpy.data.cameras.new("camera")
    cam.lens = 40
    obj = bpy.data.objects.new("camera", cam)
    bpy.context.scene.collection.objects.link(obj)
    obj.location = location
    direction = [t - l for t, l in zip(target, location)]
    from mathutils import Vector
    obj.rotation_euler = Vector(direction).to_track_quat('-Z', 'Y').to_euler()
    bpy.context.scene.camera = obj
    return obj


def add_light(kind, name, energy, location, rotation=(0, 0, 0), **props):
    light = bpy.data.lights.new(name, kind)
    light.energy = energy
    for k, v in props.items():
        setattr(light, k, v)
    obj = bpy.data.objects.new(name, light)
    bpy.context.scene.collection.objects.link(obj)
    obj.location = location
    obj.rotation_euler = [math.radians(r) for r in rotation]
    return obj


def floor(material, size=12):
    return add_object(bpy.ops.mesh.primitive_plane_add, material, size=size, location=(0, 0, 0))


def product_shot():
    """Subdivided Suzanne (metal), a dielectric sphere, a grey floor; point + sun."""
    empty_file()
    metal, _ = principled("metal", base=(0.9, 0.7, 0.4, 1), metallic=1.0, roughness=0.35)
    plastic, _ = principled("plastic", base=(0.7, 0.08, 0.05, 1), roughness=0.25)
    grey, _ = principled("floor", base=(0.5, 0.5, 0.5, 1), roughness=0.8)
    floor(grey)
    monkey = add_object(bpy.ops.mesh.primitive_monkey_add, metal, location=(-0.7, 0, 1.0),
                        rotation=(0, 0, math.radians(20)))
    mod = monkey.modifiers.new("subsurf", 'SUBSURF')
    mod.levels = 1
    bpy.ops.object.modifier_apply(modifier=mod.name)
    bpy.ops.object.shade_smooth()
    add_object(bpy.ops.mesh.primitive_uv_sphere_add, plastic, radius=0.6, location=(1.0, -0.3, 0.6),
               segments=32, ring_count=16)
    bpy.ops.object.shade_smooth()
    # A 1000 W point light and a 2 W/m^2 sun: the exporter writes 1000/4pi x 683 cd and
    # 2 x 683 lx; Blender's importer (and tripla's --light-units photometric) divide by 683.
    add_light('POINT', "key", 1000.0, (2.5, -3.0, 4.0))
    add_light('SUN', "sun", 2.0, (0, 0, 5), rotation=(40, 0, 120))
    add_camera((0.5, -6.0, 2.6), (0.1, 0, 0.8))


def textured_cube():
    """A cube with a checker base colour through a Mapping node, a roughness factor, a
    floor; a spot light."""
    empty_file()
    mat, bsdf = principled("checker", roughness=0.6)
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    tex = nodes.new("ShaderNodeTexImage")
    tex.image = checker_image("checker")
    tex.interpolation = 'Closest'
    mapping = nodes.new("ShaderNodeMapping")
    mapping.inputs["Location"].default_value = (0.1, 0.2, 0)
    mapping.inputs["Rotation"].default_value = (0, 0, math.radians(30))
    mapping.inputs["Scale"].default_value = (2.0, 1.5, 1)
    coords = nodes.new("ShaderNodeTexCoord")
    links.new(coords.outputs["UV"], mapping.inputs["Vector"])
    links.new(mapping.outputs["Vector"], tex.inputs["Vector"])
    links.new(tex.outputs["Color"], bsdf.inputs["Base Color"])
    grey, _ = principled("floor", base=(0.6, 0.6, 0.6, 1), roughness=0.9)
    floor(grey)
    add_object(bpy.ops.mesh.primitive_cube_add, mat, size=1.6, location=(0, 0, 0.8),
               rotation=(0, 0, math.radians(30)))
    add_light('SPOT', "spot", 2000.0, (1.5, -2.5, 4.5), rotation=(30, 0, 30),
              spot_size=math.radians(70), spot_blend=0.2)
    add_camera((3.2, -4.2, 3.0), (0, 0, 0.6))


def vertex_colours():
    """A sphere with a vertex colour attribute and a checker on its second UV map, a floor;
    a point light."""
    empty_file()
    mat, bsdf = principled("uv2_checker", roughness=0.5)
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    tex = nodes.new("ShaderNodeTexImage")
    tex.image = checker_image("checker2", a=(0.95, 0.95, 0.95), b=(0.3, 0.3, 0.3))
    tex.interpolation = 'Closest'
    uvmap = nodes.new("ShaderNodeUVMap")
    uvmap.uv_map = "second"
    links.new(uvmap.outputs["UV"], tex.inputs["Vector"])
    links.new(tex.outputs["Color"], bsdf.inputs["Base Color"])
    grey, _ = principled("floor", base=(0.6, 0.6, 0.6, 1), roughness=0.9)
    floor(grey)
    sphere = add_object(bpy.ops.mesh.primitive_uv_sphere_add, mat, radius=1.0, location=(0, 0, 1.0),
                        segments=32, ring_count=16)
    bpy.ops.object.shade_smooth()
    mesh = sphere.data
    # The second UV map: the first one rotated a quarter turn and tiled twice, so a texture
    # read from the wrong set lands visibly elsewhere.
    first = mesh.uv_layers[0]
    second = mesh.uv_layers.new(name="second")
    for loop in range(len(mesh.loops)):
        u, v = first.data[loop].uv
        second.data[loop].uv = (2.0 * v, 2.0 * u)
    # Vertex colours from the position: red to green around, blue up (float, linear).
    colours = mesh.color_attributes.new("Col", 'FLOAT_COLOR', 'POINT')
    for i, vert in enumerate(mesh.vertices):
        x, y, z = vert.co
        colours.data[i].color = (0.5 + 0.5 * x, 0.5 + 0.5 * y, 0.5 + 0.5 * z, 1.0)
    add_light('POINT', "key", 800.0, (-2.0, -3.0, 4.0))
    add_camera((0.0, -5.0, 2.4), (0, 0, 0.9))


def bump_normal_image(name, side=64, periods=4, amplitude=0.35):
    """A tangent-space normal map (OpenGL convention, +Y up, as glTF and Blender's Normal
    Map node read it) of the height field h = a sin(2 pi k x) sin(2 pi k y), non-colour."""
    img = bpy.data.images.new(name, side, side, alpha=False)
    img.colorspace_settings.name = 'Non-Color'
    pixels = []
    w = 2.0 * math.pi * periods
    for y in range(side):
        for x in range(side):
            u, v = (x + 0.5) / side, (y + 0.5) / side
            dx = amplitude * math.cos(w * u) * math.sin(w * v)
            dy = amplitude * math.sin(w * u) * math.cos(w * v)
            n = (-dx, -dy, 1.0)
            length = math.sqrt(sum(c * c for c in n))
            pixels += [0.5 + 0.5 * n[0] / length, 0.5 + 0.5 * n[1] / length, 0.5 + 0.5 * n[2] / length, 1.0]
    img.pixels = pixels
    img.pack()
    return img


def normal_map():
    """A floor and a cube with the same normal map (Normal Map node, tangent space, the
    UV map; the exporter writes no TANGENT, so both renderers compute MikkTSpace
    tangents); a grazing point light and a sun."""
    empty_file()
    mat, bsdf = principled("bumpy", base=(0.7, 0.6, 0.5, 1), roughness=0.45)
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    tex = nodes.new("ShaderNodeTexImage")
    tex.image = bump_normal_image("bumps")
    tex.interpolation = 'Closest'
    nmap = nodes.new("ShaderNodeNormalMap")
    nmap.space = 'TANGENT'
    nmap.inputs["Strength"].default_value = 1.0
    links.new(tex.outputs["Color"], nmap.inputs["Color"])
    links.new(nmap.outputs["Normal"], bsdf.inputs["Normal"])
    floor(mat, size=6)
    add_object(bpy.ops.mesh.primitive_cube_add, mat, size=1.4, location=(0.3, 0.4, 0.7),
               rotation=(0, 0, math.radians(25)))
    add_light('POINT', "grazing", 1500.0, (-4.0, 1.0, 1.2))
    add_light('SUN', "sun", 1.0, (0, 0, 5), rotation=(35, 0, -30))
    add_camera((2.6, -4.0, 2.8), (0, 0.2, 0.4))


def glass():
    """A solid glass sphere (Principled transmission 1, roughness 0, IOR 1.5) in front of a
    red cube and an emissive panel on a back wall, a floor; a point light. The exporter
    writes KHR_materials_transmission and KHR_materials_ior but no KHR_materials_volume."""
    empty_file()
    mat, bsdf = principled("glass", base=(1, 1, 1, 1), roughness=0.0)
    bsdf.inputs["Transmission"].default_value = 1.0
    bsdf.inputs["IOR"].default_value = 1.5
    red, _ = principled("red", base=(0.7, 0.1, 0.08, 1), roughness=0.6)
    grey, _ = principled("floor", base=(0.6, 0.6, 0.6, 1), roughness=0.9)
    panel, pbsdf = principled("panel", base=(0, 0, 0, 1), roughness=1.0)
    pbsdf.inputs["Emission"].default_value = (1.0, 0.9, 0.7, 1.0)
    pbsdf.inputs["Emission Strength"].default_value = 4.0
    floor(grey)
    add_object(bpy.ops.mesh.primitive_plane_add, grey, size=8, location=(0, 3.0, 4.0),
               rotation=(math.radians(90), 0, 0))
    add_object(bpy.ops.mesh.primitive_plane_add, panel, size=1.5, location=(-0.8, 2.95, 1.6),
               rotation=(math.radians(90), 0, 0))
    add_object(bpy.ops.mesh.primitive_cube_add, red, size=1.0, location=(0.9, 1.6, 0.5),
               rotation=(0, 0, math.radians(20)))
    add_object(bpy.ops.mesh.primitive_uv_sphere_add, mat, radius=0.8, location=(0, 0, 0.8),
               segments=48, ring_count=24)
    bpy.ops.object.shade_smooth()
    add_light('POINT', "key", 1200.0, (2.5, -2.5, 4.0))
    add_camera((0.0, -5.0, 1.8), (0, 0.5, 0.8))


def duplicates():
    """500 linked duplicates (one mesh shared by 500 objects, as Alt+D makes them; the
    exporter writes one glTF mesh and 500 nodes) of a flat-shaded icosphere on a floor,
    seeded rotations and sizes, every seventh mirrored in x; a point light and a sun."""
    import random
    empty_file()
    red, _ = principled("gem", base=(0.75, 0.2, 0.1, 1), roughness=0.4)
    grey, _ = principled("floor", base=(0.55, 0.55, 0.55, 1), roughness=0.8)
    floor(grey, size=16)
    gem = add_object(bpy.ops.mesh.primitive_ico_sphere_add, red, subdivisions=1, radius=1.0,
                     location=(0, 0, 0))
    rng = random.Random(17)
    collection = bpy.context.scene.collection
    for i in range(500):
        obj = gem if i == 0 else gem.copy()  # copy() shares the mesh data: a linked duplicate
        if i > 0:
            collection.objects.link(obj)
        size = rng.uniform(0.12, 0.22)
        obj.location = (-3.0 + 0.25 * (i % 25), -1.5 + 0.3 * (i // 25), size)
        obj.rotation_euler = (rng.uniform(0, math.pi), rng.uniform(0, math.pi), rng.uniform(0, math.pi))
        obj.scale = (-size if i % 7 == 3 else size, size, size)
    add_light('POINT', "key", 800.0, (2.0, -3.0, 3.5))
    add_light('SUN', "sun", 1.5, (0, 0, 5), rotation=(45, 0, -40))
    add_camera((0.0, -6.5, 3.6), (0, 1.0, 0))


def stripes_image(name, side=64, stripes=4):
    """Non-colour vertical stripes of 1 and 0: a clearcoat texture that turns the coat on
    and off (the exporter writes it as clearcoatTexture, R channel)."""
    img = bpy.data.images.new(name, side, side, alpha=False)
    img.colorspace_settings.name = 'Non-Color'
    pixels = []
    for y in range(side):
        for x in range(side):
            v = 1.0 if (x * stripes // side) % 2 == 0 else 0.0
            pixels += [v, v, v, 1.0]
    img.pixels = pixels
    img.pack()
    return img


def layers():
    """Clearcoat and sheen: a glossy coat (roughness 0.12: a smoother one makes the point
    light's highlight a sub-pixel spot, fireflies at 64 spp) over rough, nearly black paint
    (sphere), a coat switched on and off by a striped clearcoat texture over blue plastic
    (cube), and a rough blue
    sphere with a Velvet BSDF added to its Principled BSDF (the exporter writes the Velvet
    as KHR_materials_sheen, sheenColor = Color, sheenRoughness = Sigma; the importer makes
    it back), on a floor; a point light and a low sun behind the objects for the sheen's
    grazing response."""
    empty_file()
    paint, pbsdf = principled("coated_paint", base=(0.04, 0.01, 0.01, 1), roughness=0.7)
    pbsdf.inputs["Clearcoat"].default_value = 1.0
    pbsdf.inputs["Clearcoat Roughness"].default_value = 0.12
    striped, sbsdf = principled("striped_coat", base=(0.08, 0.2, 0.5, 1), roughness=0.5)
    sbsdf.inputs["Clearcoat Roughness"].default_value = 0.15
    nodes, links = striped.node_tree.nodes, striped.node_tree.links
    tex = nodes.new("ShaderNodeTexImage")
    tex.image = stripes_image("stripes")
    tex.interpolation = 'Closest'
    links.new(tex.outputs["Color"], sbsdf.inputs["Clearcoat"])
    cloth, cbsdf = principled("velvet_cloth", base=(0.1, 0.15, 0.45, 1), roughness=0.9)
    nodes, links = cloth.node_tree.nodes, cloth.node_tree.links
    velvet = nodes.new("ShaderNodeBsdfVelvet")
    velvet.inputs["Color"].default_value = (0.9, 0.75, 0.6, 1.0)
    velvet.inputs["Sigma"].default_value = 0.4
    add = nodes.new("ShaderNodeAddShader")
    output = nodes["Material Output"]
    links.new(cbsdf.outputs["BSDF"], add.inputs[0])
    links.new(velvet.outputs["BSDF"], add.inputs[1])
    links.new(add.outputs["Shader"], output.inputs["Surface"])
    grey, _ = principled("floor", base=(0.6, 0.6, 0.6, 1), roughness=0.8)
    floor(grey)
    add_object(bpy.ops.mesh.primitive_uv_sphere_add, paint, radius=0.7, location=(-1.3, 0, 0.7),
               segments=48, ring_count=24)
    bpy.ops.object.shade_smooth()
    add_object(bpy.ops.mesh.primitive_cube_add, striped, size=1.1, location=(0.1, 0.9, 0.55),
               rotation=(0, 0, math.radians(25)))
    add_object(bpy.ops.mesh.primitive_uv_sphere_add, cloth, radius=0.7, location=(1.4, -0.1, 0.7),
               segments=48, ring_count=24)
    bpy.ops.object.shade_smooth()
    add_light('POINT', "key", 1000.0, (-1.5, -4.0, 3.5))
    add_light('SUN', "rim", 3.0, (0, 0, 5), rotation=(75, 0, 170))
    add_camera((0.2, -5.5, 2.2), (0.05, 0.2, 0.6))


SCENES = {"product": product_shot, "textured": textured_cube, "vertex-colours": vertex_colours,
          "normal-map": normal_map, "glass": glass, "duplicates": duplicates, "layers": layers}


def export(path, lighting_mode='SPEC'):
    bpy.ops.export_scene.gltf(filepath=path, export_format='GLB', export_cameras=True,
                              export_lights=True, convert_lighting_mode=lighting_mode)


def render_reference(glb, exr, spp):
    scene = empty_file()
    bpy.ops.import_scene.gltf(filepath=glb)
    cams = [o for o in scene.objects if o.type == 'CAMERA']
    scene.camera = cams[0]
    for o in scene.objects:
        if o.type == 'LIGHT':
            o.data.shadow_soft_size = 0.0
            if o.data.type == 'SUN':
                o.data.angle = 0.0
    scene.render.engine = 'CYCLES'
    c = scene.cycles
    c.device = 'CPU'
    c.samples = spp
    c.use_adaptive_sampling = False
    c.use_denoising = False
    c.seed = 1000
    c.max_bounces = MAX_BOUNCES
    c.diffuse_bounces = c.glossy_bounces = c.transmission_bounces = MAX_BOUNCES
    c.sample_clamp_direct = c.sample_clamp_indirect = 0.0
    c.light_sampling_threshold = 0.0
    c.blur_glossy = 0.0
    c.pixel_filter_type = 'BOX'
    c.filter_width = 1.0
    scene.view_settings.view_transform = 'Standard'
    scene.render.film_transparent = False
    settings = scene.render.image_settings
    settings.file_format = 'OPEN_EXR'
    settings.color_depth = '16'
    settings.exr_codec = 'ZIP'
    settings.color_mode = 'RGB'
    scene.render.filepath = exr
    bpy.ops.render.render(write_still=True)


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("--refs", required=True)
    ap.add_argument("--spp", type=int, default=1024)
    ap.add_argument("--only", default="")
    ap.add_argument("--no-render", action="store_true")
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    os.makedirs(a.refs, exist_ok=True)
    for name, build in SCENES.items():
        if a.only and name != a.only:
            continue
        glb = os.path.abspath(os.path.join(a.out, name + ".glb"))
        build()
        export(glb)
        if name == "textured":
            # The same scene in the exporter's other lighting modes ("Unitless", "Raw"):
            # the importer turns each back into the same Blender lights, so the tests read
            # them with --light-units radiometric / blender-raw against the same reference.
            export(glb.replace(".glb", "-unitless.glb"), 'COMPAT')
            export(glb.replace(".glb", "-raw.glb"), 'RAW')
        if not a.no_render:
            render_reference(glb, os.path.abspath(os.path.join(a.refs, name + ".exr")), a.spp)


main()
