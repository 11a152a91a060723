#!/usr/bin/env python3
"""Writes the open benchmark scenes beside cornell-bunny: the Stanford bunny
(cornell-bunny's mesh, in world space) standing on a 20 x 20 floor under one
1 x 1 area light, open to a black sky, so that most paths escape after a
bounce or two. Three materials on the bunny, one glTF file each, sharing one
buffer:

  open-bunny.gltf        Lambertian, reflectance 0.8
  open-bunny-metal.gltf  GGX metal: metallicFactor 1, roughnessFactor 0.3
                         (alpha 0.09), baseColor copper (0.95, 0.64, 0.54)
  open-bunny-glass.gltf  solid glass: KHR_materials_transmission 1,
                         KHR_materials_ior 1.5, KHR_materials_volume
                         thickness 1, roughness 0

and their Mitsuba 3 twin in mitsuba/ (one PLY per object, world space, and
scene.json / scene-metal.json / scene-glass.json for
tools/mitsuba_env_render.py --scene-json, whose `bsdf` entries are Mitsuba's
`principled` with metallic 1 and roughness 0.3 — Schlick's Fresnel from the
base colour and alpha = roughness², as glTF — and `dielectric` with
int_ior 1.5). Camera: 320 x 240 (aspect 4:3), yfov 40 degrees, at
(0, 0.3, 3.2) looking at (0, -0.55, 0). Light: radiance 10, facing down, at
y = 1.2 over the bunny. Floor: reflectance 0.5 at y = -1 (where
cornell-bunny's floor is, so the bunny stands on it).

usage: make_open_scenes.py [--source scenes/cornell-bunny.gltf] [--out scenes/open-bunny]
"""
import argparse, json, math, os

import numpy as np

from scene_files import GltfBuffer, look_at_matrix, write_ply

CAMERA_POS = (0.0, 0.3, 3.2)
CAMERA_TARGET = (0.0, -0.55, 0.0)
CAMERA_YFOV_DEG = 40.0
ASPECT = 4.0 / 3.0
LIGHT_RADIANCE = 10.0


def load_bunny(path):
    """cornell-bunny's bunny mesh with its node's matrix applied."""
    g = json.load(open(path))
    node = next(n for n in g['nodes'] if n.get('name') == 'bunny')
    prim = g['meshes'][node['mesh']]['primitives'][0]
    blob = open(os.path.join(os.path.dirname(path), g['buffers'][0]['uri']), 'rb').read()

    def read(acc_index, dtype, width):
        acc = g['accessors'][acc_index]
        view = g['bufferViews'][acc['bufferView']]
        start = view.get('byteOffset', 0) + acc.get('byteOffset', 0)
        n = acc['count'] * width
        return np.frombuffer(blob, dtype=dtype, count=n, offset=start).reshape(-1, width)

    pos = read(prim['attributes']['POSITION'], '<f4', 3).astype(np.float64)
    tri = read(prim['indices'], '<u4', 1).reshape(-1, 3)
    m = np.array(node['matrix'], dtype=np.float64).reshape(4, 4).T  # column-major
    world = (np.c_[pos, np.ones(len(pos))] @ m.T)[:, :3]
    return world.astype(np.float32), tri.astype(np.uint32)


def quad(y, half, facing_up, cx=0.0, cz=0.0):
    p = np.array([[cx - half, y, cz - half], [cx + half, y, cz - half],
                  [cx + half, y, cz + half], [cx - half, y, cz + half]], dtype=np.float32)
    # Counter-clockwise seen from +y is (0, 3, 2), (0, 2, 1): normal +y.
    t = np.array([[0, 3, 2], [0, 2, 1]] if facing_up else [[0, 1, 2], [0, 2, 3]], dtype=np.uint32)
    n = np.cross(p[t[0][1]] - p[t[0][0]], p[t[0][2]] - p[t[0][0]])
    assert (n[1] > 0) == facing_up
    return p, t


def base(color):
    return {'baseColorFactor': [*color, 1.0], 'metallicFactor': 0.0, 'roughnessFactor': 1.0}


BUNNY_MATERIALS = {
    '': ({'name': 'bunny', 'pbrMetallicRoughness': base((0.8, 0.8, 0.8))},
         {'color': [0.8, 0.8, 0.8]}),
    '-metal': ({'name': 'bunny-metal', 'pbrMetallicRoughness': {
        'baseColorFactor': [0.95, 0.64, 0.54, 1.0], 'metallicFactor': 1.0, 'roughnessFactor': 0.3}},
        {'color': [0.95, 0.64, 0.54],
         'bsdf': {'type': 'principled', 'base_color': {'type': 'rgb', 'value': [0.95, 0.64, 0.54]},
                  'metallic': 1.0, 'roughness': 0.3}}),
    '-glass': ({'name': 'bunny-glass', 'pbrMetallicRoughness': {
        'baseColorFactor': [1.0, 1.0, 1.0, 1.0], 'metallicFactor': 0.0, 'roughnessFactor': 0.0},
        'extensions': {'KHR_materials_transmission': {'transmissionFactor': 1.0},
                       'KHR_materials_ior': {'ior': 1.5},
                       'KHR_materials_volume': {'thicknessFactor': 1.0}}},
        {'color': [1.0, 1.0, 1.0], 'bsdf': {'type': 'dielectric', 'int_ior': 1.5, 'ext_ior': 1.0}}),
}


def write_buffer(out_dir, meshes):
    buf = GltfBuffer()
    for pos, tri in meshes.values():
        buf.mesh(pos, tri)
    with open(os.path.join(out_dir, 'open-bunny.bin'), 'wb') as f:
        f.write(buf.blob)
    return buf.views, buf.accessors, len(buf.blob)


def write_gltf(out_dir, suffix, meshes, views, accessors, blob_len):
    bunny_material = BUNNY_MATERIALS[suffix][0]
    materials = [{'name': 'floor', 'pbrMetallicRoughness': base((0.5, 0.5, 0.5))},
                 {'name': 'light', 'pbrMetallicRoughness': base((0.0, 0.0, 0.0)), 'emissiveFactor': [1.0, 1.0, 1.0],
                  'extensions': {'KHR_materials_emissive_strength': {'emissiveStrength': LIGHT_RADIANCE}}},
                 bunny_material]
    gl_meshes, nodes = [], []
    for i, name in enumerate(meshes):
        gl_meshes.append({'name': name, 'primitives': [{'attributes': {'POSITION': 2 * i}, 'indices': 2 * i + 1,
                                                        'material': i, 'mode': 4}]})
        nodes.append({'name': name, 'mesh': i})
    nodes.append({'name': 'camera', 'camera': 0, 'matrix': look_at_matrix(CAMERA_POS, CAMERA_TARGET)})
    used = sorted({'KHR_materials_emissive_strength', *bunny_material.get('extensions', {})})
    gltf = {
        'asset': {'version': '2.0', 'generator': 'tools/make_open_scenes.py'},
        'extensionsUsed': used,
        'scene': 0,
        'scenes': [{'name': 'open-bunny' + suffix, 'nodes': list(range(len(nodes)))}],
        'nodes': nodes,
        'cameras': [{'type': 'perspective', 'perspective': {
            'yfov': math.radians(CAMERA_YFOV_DEG), 'aspectRatio': ASPECT, 'znear': 0.01}}],
        'meshes': gl_meshes,
        'materials': materials,
        'accessors': accessors,
        'bufferViews': views,
        'buffers': [{'uri': 'open-bunny.bin', 'byteLength': blob_len}],
    }
    with open(os.path.join(out_dir, f'open-bunny{suffix}.gltf'), 'w') as f:
        json.dump(gltf, f, indent=1)
        f.write('\n')


def write_mitsuba_twin(out_dir, meshes):
    d = os.path.join(out_dir, 'mitsuba')
    os.makedirs(d, exist_ok=True)
    for name, (pos, tri) in meshes.items():
        write_ply(os.path.join(d, name + '.ply'), pos, tri)
    camera = {'position': list(CAMERA_POS), 'look_at': list(CAMERA_TARGET), 'yfov_deg': CAMERA_YFOV_DEG,
              'aspect': ASPECT}
    for suffix, (_, bunny) in BUNNY_MATERIALS.items():
        meta = {'floor': {'color': [0.5, 0.5, 0.5]},
                'light': {'color': [0.0, 0.0, 0.0], 'radiance': [LIGHT_RADIANCE] * 3},
                'bunny': bunny, '_camera': camera}
        with open(os.path.join(d, f'scene{suffix}.json'), 'w') as f:
            json.dump(meta, f, indent=1)
            f.write('\n')


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--source', default='scenes/cornell-bunny.gltf')
    ap.add_argument('--out', default='scenes/open-bunny')
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    bunny = load_bunny(a.source)
    meshes = {'floor': quad(-1.0, 10.0, True), 'light': quad(1.2, 0.5, False), 'bunny': bunny}
    views, accessors, blob_len = write_buffer(a.out, meshes)
    for suffix in BUNNY_MATERIALS:
        write_gltf(a.out, suffix, meshes, views, accessors, blob_len)
    write_mitsuba_twin(a.out, meshes)
    print(f'wrote {a.out}: open-bunny.bin, ' + ', '.join(f'open-bunny{s}.gltf' for s in BUNNY_MATERIALS) +
          ', mitsuba/')


if __name__ == '__main__':
    main()
