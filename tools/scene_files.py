"""Pieces the scene generators share (tools/make_env_check_scene.py,
tools/make_open_scenes.py): a glTF camera node matrix, a glTF binary buffer
of 4-byte-aligned views, and binary PLY files for the scenes' Mitsuba twins."""
import struct

import numpy as np


def look_at_matrix(eye, target):
    """Column-major glTF node matrix of a camera at `eye` looking at `target`
    (it looks down its local -Z), +Y up."""
    eye, target = np.asarray(eye, dtype=np.float64), np.asarray(target, dtype=np.float64)
    z = eye - target
    z /= np.linalg.norm(z)
    x = np.cross([0.0, 1.0, 0.0], z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    m = np.identity(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = x, y, z, eye
    return [float(f) for f in m.T.reshape(-1)]


class GltfBuffer:
    """One glTF buffer: bufferViews aligned to 4 bytes, with their accessors."""

    def __init__(self):
        self.blob = bytearray()
        self.views, self.accessors = [], []

    def view(self, data, target):
        while len(self.blob) % 4:
            self.blob.append(0)
        self.views.append({'buffer': 0, 'byteOffset': len(self.blob), 'byteLength': len(data), 'target': target})
        self.blob.extend(data)
        return len(self.views) - 1

    def mesh(self, pos, tri):
        """POSITION (float VEC3, with min and max) and uint32 indices; returns their accessor indices."""
        pv = self.view(pos.astype('<f4').tobytes(), 34962)
        iv = self.view(tri.astype('<u4').tobytes(), 34963)
        self.accessors.append({'bufferView': pv, 'componentType': 5126, 'count': len(pos), 'type': 'VEC3',
                               'min': [float(x) for x in pos.min(0)], 'max': [float(x) for x in pos.max(0)]})
        self.accessors.append({'bufferView': iv, 'componentType': 5125, 'count': int(tri.size), 'type': 'SCALAR'})
        return len(self.accessors) - 2, len(self.accessors) - 1


def write_ply(path, pos, tri):
    """A binary little-endian PLY of float vertices and triangle faces."""
    head = ('ply\nformat binary_little_endian 1.0\n'
            f'element vertex {len(pos)}\nproperty float x\nproperty float y\nproperty float z\n'
            f'element face {len(tri)}\nproperty list uchar int vertex_indices\nend_header\n')
    with open(path, 'wb') as f:
        f.write(head.encode('ascii'))
        f.write(pos.astype('<f4').tobytes())
        for t in tri:
            f.write(struct.pack('<Biii', 3, *map(int, t)))
