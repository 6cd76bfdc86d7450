"""Renders a glTF scene with Blender's Cycles (CPU) under the race's settings, to a linear EXR.
Run inside Blender:

    blender -b --factory-startup --python-exit-code 1 -P tools/peer_race/cycles_render.py -- \
        SCENE.gltf OUT.exr --width W --height H --spp N [--seed S] [--threads 2] [--max-bounces 7]

The settings of docs/performance.md's race against Cycles: the glTF imported by Blender's
importer into an empty file (black world), every material replaced by a Diffuse BSDF of the
glTF base colour plus, where the glTF material emits, an Emission of emissiveFactor x
KHR_materials_emissive_strength on front faces only (tripla's emitters are one-sided unless
doubleSided, Cycles' emit from both faces); adaptive sampling, denoising, clamping and the
light threshold off; a 1-pixel box filter; the Standard view; max_bounces for every kind of
bounce = tripla's --max-depth - 1. The materials are read from the glTF's JSON (the
importer's Principled nodes would add the glTF BRDF's specular lobe, which tripla's
KHR_materials_specular 0 removes). Prints "cycles_render_s S": the wall time of the render
call alone (no start-up, no import).
"""
import argparse
import json
import struct
import sys
import time

import bpy

# Debian 12's Blender 3.4.1 importer uses numpy.bool, an alias NumPy 1.24 removed.
try:
    import numpy
    if not hasattr(numpy, "bool"):
        numpy.bool = bool
except ImportError:  # the importer then fails by itself, naming what is missing
    pass


def gltf_json(path):
    with open(path, 'rb') as f:
        data = f.read()
    if data[:4] == b'glTF':  # .glb: the JSON chunk follows the 12-byte header
        length = struct.unpack('<I', data[12:16])[0]
        return json.loads(data[20:20 + length])
    return json.loads(data)


def replace_materials(doc):
    for m in doc.get('materials', []):
        name = m.get('name')
        mat = bpy.data.materials.get(name) if name else None
        if mat is None:
            continue
        pbr = m.get('pbrMetallicRoughness', {})
        base = pbr.get('baseColorFactor', [1, 1, 1, 1])[:3]
        strength = m.get('extensions', {}).get('KHR_materials_emissive_strength', {}).get('emissiveStrength', 1.0)
        emissive = [c * strength for c in m.get('emissiveFactor', [0, 0, 0])]
        mat.use_nodes = True
        nodes, links = mat.node_tree.nodes, mat.node_tree.links
        nodes.clear()
        out = nodes.new('ShaderNodeOutputMaterial')
        diffuse = nodes.new('ShaderNodeBsdfDiffuse')
        diffuse.inputs['Color'].default_value = (*base, 1.0)
        diffuse.inputs['Roughness'].default_value = 0.0
        if max(emissive) <= 0.0:
            links.new(diffuse.outputs['BSDF'], out.inputs['Surface'])
            continue
        emission = nodes.new('ShaderNodeEmission')
        emission.inputs['Color'].default_value = (*emissive, 1.0)
        emission.inputs['Strength'].default_value = 1.0
        add = nodes.new('ShaderNodeAddShader')
        links.new(diffuse.outputs['BSDF'], add.inputs[0])
        links.new(emission.outputs['Emission'], add.inputs[1])
        if m.get('doubleSided', False):
            links.new(add.outputs['Shader'], out.inputs['Surface'])
            continue
        geometry = nodes.new('ShaderNodeNewGeometry')
        mix = nodes.new('ShaderNodeMixShader')
        links.new(geometry.outputs['Backfacing'], mix.inputs['Fac'])
        links.new(add.outputs['Shader'], mix.inputs[1])
        links.new(diffuse.outputs['BSDF'], mix.inputs[2])
        links.new(mix.outputs['Shader'], out.inputs['Surface'])


def main():
    argv = sys.argv[sys.argv.index('--') + 1:] if '--' in sys.argv else []
    ap = argparse.ArgumentParser()
    ap.add_argument('scene')
    ap.add_argument('out')
    ap.add_argument('--width', type=int, required=True)
    ap.add_argument('--height', type=int, required=True)
    ap.add_argument('--spp', type=int, required=True)
    ap.add_argument('--seed', type=int, default=0)
    ap.add_argument('--threads', type=int, default=2)
    ap.add_argument('--max-bounces', type=int, default=7)
    a = ap.parse_args(argv)

    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    bpy.ops.import_scene.gltf(filepath=a.scene)
    replace_materials(gltf_json(a.scene))
    scene.camera = [o for o in scene.objects if o.type == 'CAMERA'][0]
    r = scene.render
    r.resolution_x, r.resolution_y, r.resolution_percentage = a.width, a.height, 100
    r.threads_mode = 'FIXED'
    r.threads = a.threads
    r.engine = 'CYCLES'
    c = scene.cycles
    c.device = 'CPU'
    c.samples = a.spp
    c.seed = a.seed
    c.use_adaptive_sampling = False
    c.use_denoising = False
    c.max_bounces = a.max_bounces
    c.diffuse_bounces = c.glossy_bounces = c.transmission_bounces = a.max_bounces
    c.volume_bounces = c.transparent_max_bounces = a.max_bounces
    c.sample_clamp_direct = c.sample_clamp_indirect = 0.0
    c.light_sampling_threshold = 0.0
    c.blur_glossy = 0.0
    c.caustics_reflective = c.caustics_refractive = True
    c.pixel_filter_type = 'BOX'
    c.filter_width = 1.0
    scene.view_settings.view_transform = 'Standard'
    r.film_transparent = False
    s = r.image_settings
    s.file_format = 'OPEN_EXR'
    s.color_depth = '32'
    s.exr_codec = 'ZIP'
    s.color_mode = 'RGB'
    r.filepath = a.out
    start = time.perf_counter()
    bpy.ops.render.render(write_still=True)
    print('cycles_render_s %.3f' % (time.perf_counter() - start))


main()
