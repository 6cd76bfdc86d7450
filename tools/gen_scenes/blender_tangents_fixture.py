# Writes tests/unit/scene/data/blender_tangents.glb with Blender's own exporter, so that
# tripla's MikkTSpace (core/scene/tangents.*) can be compared with the reference
# implementation Blender ships (MikkTSpace, computed by Blender and written as TANGENT).
# Run from the repository root:  blender -b -P tools/gen_scenes/blender_tangents_fixture.py
# (Debian 12's blender 3.4.1, exporter io_scene_gltf2 3.4.50). The test that reads it is
# tests/unit/scene/tangents_test.cpp, MikkTSpace.MatchesBlendersTangents.
#
# Suzanne (smooth, Smart UV Project: many uv islands and seams) and a 4 x 4 grid, both
# triangulated by a modifier before export, so that Blender's MikkTSpace sees the same
# triangles as the exported file (on quads it splits along its own diagonal, which the
# exporter need not share), with a normal-mapped material so the exporter keeps uvs.
import os

import bpy

out = os.path.join(os.getcwd(), 'tests', 'unit', 'scene', 'data', 'blender_tangents.glb')
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.mesh.primitive_monkey_add(size=2)
bpy.ops.object.shade_smooth()
bpy.ops.object.mode_set(mode='EDIT')
bpy.ops.mesh.select_all(action='SELECT')
bpy.ops.uv.smart_project()
bpy.ops.object.mode_set(mode='OBJECT')
bpy.ops.mesh.primitive_grid_add(x_subdivisions=4, y_subdivisions=4, size=2, location=(3, 0, 0))
mat = bpy.data.materials.new('bumpy')
mat.use_nodes = True
nodes = mat.node_tree.nodes
img = bpy.data.images.new('flat_normal', 4, 4)
img.generated_color = (0.5, 0.5, 1.0, 1.0)
img.colorspace_settings.name = 'Non-Color'
tex = nodes.new('ShaderNodeTexImage')
tex.image = img
nmap = nodes.new('ShaderNodeNormalMap')
mat.node_tree.links.new(tex.outputs['Color'], nmap.inputs['Color'])
mat.node_tree.links.new(nmap.outputs['Normal'], nodes['Principled BSDF'].inputs['Normal'])
for o in bpy.data.objects:
    o.data.materials.append(mat)
    o.modifiers.new('triangulate', 'TRIANGULATE')
bpy.ops.export_scene.gltf(filepath=out, export_format='GLB', export_tangents=True, export_apply=True)
