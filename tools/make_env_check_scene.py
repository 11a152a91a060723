#!/usr/bin/env python3
"""Generates scenes/env-check/: a test scene for the environment light, and its maps.

Everything is computed from the constants below, so running it again writes
the same geometry and the same texels:

  env-check.gltf + env-check.bin  a grey Lambertian UV sphere resting on a grey
                                  Lambertian floor quad, one perspective camera,
                                  no lights (the environment lights it)
  mitsuba/                        the same triangles as PLY files plus scene.json,
                                  for tools/mitsuba_env_render.py
  sky.exr                         128 x 64 equirectangular sky with a sun, in
                                  Tessera's texel-centre convention
  sky_mitsuba.exr                 the same radiance function on the grid Mitsuba 3's
                                  `envmap` interpolates on (128 x 129, see below)

Conventions (those of lights/environment_light.h): +Y up, right-handed; a
direction d has u = atan2(d.x, -d.z) / 2pi (mod 1) and v = acos(d.y) / pi.
Tessera puts texel (i, j) of a W x H map at u = (i + 1/2)/W, v = (j + 1/2)/H
and interpolates bilinearly, wrapping in u and clamping in v.

Mitsuba 3's `envmap` (src/emitters/envmap.cpp) also puts column i at
u = (i + 1/2)/W and wraps (it appends a copy of column 0), but puts row j of
an H'-row map at v = j/(H' - 1): the first row on the +Y pole, the last on the
-Y pole. Tessera's bilinear function is, along v, piecewise linear with knots
at the row centres (j + 1/2)/H and constant beyond the first and last centre.
Every one of those knots, and both poles, is a node of the uniform grid
v = k/(2H), k = 0..2H; so sampling Tessera's lookup there (H' = 2H + 1 rows,
the same W columns) gives a map whose Mitsuba interpolation is the same
function as Tessera's interpolation of sky.exr, at every direction, not only
at the nodes. --verify checks this against Mitsuba's own envmap plugin.

Usage: make_env_check_scene.py [OUT_DIR (default scenes/env-check)] [--verify]
Needs numpy and mitsuba (its Bitmap writes the EXR files).
"""
import argparse, json, math, os, sys

import numpy as np

from scene_files import GltfBuffer, look_at_matrix, write_ply

# --- scene -----------------------------------------------------------------
SPHERE_CENTRE = (0.0, 0.5, 0.0)
SPHERE_RADIUS = 0.5
SPHERE_STACKS, SPHERE_SLICES = 24, 48   # latitude bands, longitude segments
SPHERE_COLOR = (0.8, 0.8, 0.8)
FLOOR_HALF = 2.0                        # y = 0, x and z in [-2, 2]
FLOOR_COLOR = (0.5, 0.5, 0.5)
CAMERA_POS = (0.0, 1.2, 3.2)
CAMERA_TARGET = (0.0, 0.45, 0.0)
CAMERA_YFOV_DEG = 40.0

# --- sky -------------------------------------------------------------------
MAP_W, MAP_H = 128, 64
ZENITH = np.array([0.3, 0.5, 1.0]) * 0.6
HORIZON = np.array([0.9, 0.9, 1.0]) * 0.8
GROUND = np.array([0.3, 0.25, 0.2]) * 0.3
SUN_U = 0.15                            # azimuth phi = 2 pi u, from -Z towards +X
SUN_ELEVATION_DEG = 35.0
SUN_RADIUS_RAD = 3.0 * math.pi / MAP_H  # three texel heights (8.4375 degrees)
# (2000, 1900, 1700) x 0.08: the sun then gives about 4x the sky's irradiance
# on the floor (printed by this script).
SUN_RADIANCE = np.array([160.0, 152.0, 136.0])
LUMINANCE = np.array([0.2126, 0.7152, 0.0722])


def sun_direction():
    phi, e = 2.0 * math.pi * SUN_U, math.radians(SUN_ELEVATION_DEG)
    return np.array([math.sin(phi) * math.cos(e), math.sin(e), -math.cos(phi) * math.cos(e)])


def uv_to_dir(u, v):
    phi, theta = 2.0 * np.pi * u, np.pi * v
    return np.stack([np.sin(theta) * np.sin(phi), np.cos(theta), -np.sin(theta) * np.cos(phi)], -1)


def dir_to_uv(d):
    u = np.arctan2(d[..., 0], -d[..., 2]) / (2.0 * np.pi)
    u = u - np.floor(u)
    v = np.arctan2(np.hypot(d[..., 0], d[..., 2]), d[..., 1]) / np.pi
    return u, v


def sky_radiance(d, with_sun=True):
    """The analytic sky: a gradient in sin(elevation) above the horizon, a
    constant ground below it, and a disk-shaped sun."""
    y = d[..., 1]
    s = np.clip(y, 0.0, 1.0)[..., None]
    L = np.where((y >= 0.0)[..., None], HORIZON * (1.0 - s) + ZENITH * s, GROUND)
    if with_sun:
        in_sun = (d @ sun_direction()) > math.cos(SUN_RADIUS_RAD)
        L = L + in_sun[..., None] * SUN_RADIANCE
    return L


def tessera_map(with_sun=True):
    """H x W x 3: the analytic sky at the texel centres."""
    u = (np.arange(MAP_W) + 0.5) / MAP_W
    v = (np.arange(MAP_H) + 0.5) / MAP_H
    U, V = np.meshgrid(u, v)
    return sky_radiance(uv_to_dir(U, V), with_sun)


def tessera_lookup(T, u, v):
    """EnvironmentLight::lookup: bilinear between texel centres, wrap u, clamp v."""
    h, w, _ = T.shape
    x, y = u * w - 0.5, v * h - 0.5
    x0, y0 = np.floor(x), np.floor(y)
    fx, fy = (x - x0)[..., None], (y - y0)[..., None]
    i0 = x0.astype(np.int64) % w
    i1 = (i0 + 1) % w
    j0 = np.clip(y0.astype(np.int64), 0, h - 1)
    j1 = np.clip(y0.astype(np.int64) + 1, 0, h - 1)
    return ((1 - fy) * ((1 - fx) * T[j0, i0] + fx * T[j0, i1]) +
            fy * ((1 - fx) * T[j1, i0] + fx * T[j1, i1]))


def mitsuba_map(T):
    """(2H + 1) x W x 3: Tessera's lookup of T at Mitsuba's texel nodes
    u = (i + 1/2)/W, v = k/(2H)."""
    h, w, _ = T.shape
    u = (np.arange(w) + 0.5) / w
    v = np.arange(2 * h + 1) / (2.0 * h)
    U, V = np.meshgrid(u, v)
    M = tessera_lookup(T, U, V)
    # The same in closed form: odd rows are T's rows, even rows the mean of
    # the two neighbouring rows (the first and last row at the poles).
    Tp = np.concatenate([T[:1], T, T[-1:]])
    closed = np.empty_like(M)
    closed[1::2] = T
    closed[0::2] = 0.5 * (Tp[:-1] + Tp[1:])
    assert np.allclose(M, closed, rtol=1e-12, atol=1e-12)
    return M


def floor_irradiance(T, n_u=2048, n_v=1024):
    """Irradiance on an upward-facing, unoccluded surface from the bilinear map T."""
    u = (np.arange(n_u) + 0.5) / n_u
    v = (np.arange(n_v) + 0.5) / n_v * 0.5          # upper hemisphere
    U, V = np.meshgrid(u, v)
    d = uv_to_dir(U, V)
    w = d[..., 1] * np.sin(np.pi * V) * (2.0 * np.pi / n_u) * (0.5 * np.pi / n_v)
    return (tessera_lookup(T, U, V) * w[..., None]).sum((0, 1))


# --- geometry --------------------------------------------------------------
def sphere_mesh():
    """UV sphere: a vertex at each pole, SPHERE_STACKS - 1 rings of
    SPHERE_SLICES vertices; triangles counter-clockwise seen from outside."""
    cx, cy, cz = SPHERE_CENTRE
    r = SPHERE_RADIUS
    pos = [(cx, cy + r, cz)]
    for i in range(1, SPHERE_STACKS):
        theta = math.pi * i / SPHERE_STACKS
        for k in range(SPHERE_SLICES):
            phi = 2.0 * math.pi * k / SPHERE_SLICES
            pos.append((cx + r * math.sin(theta) * math.cos(phi), cy + r * math.cos(theta),
                        cz - r * math.sin(theta) * math.sin(phi)))
    pos.append((cx, cy - r, cz))
    bottom = len(pos) - 1
    ring = lambda i, k: 1 + (i - 1) * SPHERE_SLICES + k % SPHERE_SLICES
    tri = []
    # With phi growing from +X towards -Z, (a, b) along a ring and c towards
    # the equator from the top gives cross(b - a, c - a) pointing outwards.
    for k in range(SPHERE_SLICES):
        tri.append((0, ring(1, k), ring(1, k + 1)))
    for i in range(1, SPHERE_STACKS - 1):
        for k in range(SPHERE_SLICES):
            a, b = ring(i, k), ring(i, k + 1)
            c, d = ring(i + 1, k), ring(i + 1, k + 1)
            tri.append((a, c, d))
            tri.append((a, d, b))
    for k in range(SPHERE_SLICES):
        tri.append((bottom, ring(SPHERE_STACKS - 1, k + 1), ring(SPHERE_STACKS - 1, k)))
    return np.array(pos, np.float32), np.array(tri, np.uint32)


def floor_mesh():
    h = FLOOR_HALF
    pos = np.array([(-h, 0, -h), (-h, 0, h), (h, 0, h), (h, 0, -h)], np.float32)
    return pos, np.array([(0, 1, 2), (0, 2, 3)], np.uint32)


def check_outward(pos, tri, centre=None, up=None):
    p = pos.astype(np.float64)
    a, b, c = p[tri[:, 0]], p[tri[:, 1]], p[tri[:, 2]]
    n = np.cross(b - a, c - a)
    assert (np.linalg.norm(n, axis=1) > 0).all(), 'degenerate triangle'
    if centre is not None:
        assert ((n * ((a + b + c) / 3 - np.array(centre))).sum(1) > 0).all(), 'inward triangle'
    if up is not None:
        assert (n @ np.array(up) > 0).all(), 'floor faces down'


def camera_matrix():
    """Column-major glTF node matrix: the camera looks down its local -Z, +Y up."""
    return look_at_matrix(CAMERA_POS, CAMERA_TARGET)


def write_gltf(out_dir, meshes):
    buf = GltfBuffer()
    gl_meshes, materials, nodes = [], [], []
    for name, (pos, tri, color) in meshes.items():
        pa, ia = buf.mesh(pos, tri)
        materials.append({'name': name, 'pbrMetallicRoughness': {
            'baseColorFactor': [*color, 1.0], 'metallicFactor': 0.0, 'roughnessFactor': 1.0}})
        gl_meshes.append({'name': name, 'primitives': [{
            'attributes': {'POSITION': pa}, 'indices': ia,
            'material': len(materials) - 1, 'mode': 4}]})
        nodes.append({'name': name, 'mesh': len(gl_meshes) - 1})
    nodes.append({'name': 'camera', 'camera': 0, 'matrix': camera_matrix()})
    gltf = {
        'asset': {'version': '2.0', 'generator': 'tools/make_env_check_scene.py'},
        'scene': 0,
        'scenes': [{'name': 'env-check', 'nodes': list(range(len(nodes)))}],
        'nodes': nodes,
        'cameras': [{'type': 'perspective', 'perspective': {
            'yfov': math.radians(CAMERA_YFOV_DEG), 'aspectRatio': 1.0, 'znear': 0.01}}],
        'meshes': gl_meshes,
        'materials': materials,
        'accessors': buf.accessors,
        'bufferViews': buf.views,
        'buffers': [{'uri': 'env-check.bin', 'byteLength': len(buf.blob)}],
    }
    with open(os.path.join(out_dir, 'env-check.bin'), 'wb') as f:
        f.write(buf.blob)
    with open(os.path.join(out_dir, 'env-check.gltf'), 'w') as f:
        json.dump(gltf, f, indent=1)
        f.write('\n')


def write_mitsuba_twin(out_dir, meshes):
    d = os.path.join(out_dir, 'mitsuba')
    os.makedirs(d, exist_ok=True)
    meta = {}
    for name, (pos, tri, color) in meshes.items():
        write_ply(os.path.join(d, name + '.ply'), pos, tri)
        meta[name] = {'color': list(color)}
    meta['_camera'] = {'position': list(CAMERA_POS), 'look_at': list(CAMERA_TARGET),
                       'yfov_deg': CAMERA_YFOV_DEG, 'aspect': 1.0}
    with open(os.path.join(d, 'scene.json'), 'w') as f:
        json.dump(meta, f, indent=1)
        f.write('\n')


def write_exr(path, arr):
    import mitsuba as mi
    if mi.variant() is None:
        mi.set_variant('scalar_rgb')
    mi.Bitmap(np.ascontiguousarray(arr, dtype=np.float32)).write(path)


def read_exr(path):
    import mitsuba as mi
    if mi.variant() is None:
        mi.set_variant('scalar_rgb')
    return np.array(mi.Bitmap(path), dtype=np.float64)


def verify(out_dir, n=200000, seed=1):
    """Mitsuba's envmap plugin on sky_mitsuba.exr against Tessera's lookup of
    sky.exr, at random directions, unrotated and turned by 90 degrees."""
    import mitsuba as mi
    if mi.variant() is None:
        mi.set_variant('scalar_rgb')
    T = read_exr(os.path.join(out_dir, 'sky.exr'))
    rng = np.random.default_rng(seed)
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    # Directions right on the nodes, the seam, the horizon and the sun as well.
    # Not d = -Y exactly: Mitsuba 3.5's envmap wraps v as it wraps u, so v = 1
    # reads the +Y pole's row (a single direction, never met in a render).
    h, w, _ = T.shape
    extra = []
    for uu in [0.0, 0.5 / w, 0.25, 0.5, 1 - 0.5 / w, SUN_U]:
        for vv in [0.0, 0.5 / h, 0.5, 0.5 - 0.5 / h, 1 - 0.5 / h, 1 - 1e-3, 0.3]:
            extra.append(uv_to_dir(np.array(uu), np.array(vv)))
    extra.append(sun_direction())
    d = np.concatenate([np.array(extra), d])
    worst = {}
    for rot in (0.0, 90.0):
        emitter = mi.load_dict({'type': 'envmap', 'filename': os.path.join(out_dir, 'sky_mitsuba.exr'),
                                'to_world': mi.ScalarTransform4f().rotate([0, 1, 0], rot)})
        got = np.empty((len(d), 3))
        si = mi.SurfaceInteraction3f()
        for k, dk in enumerate(d):
            si.wi = mi.Vector3f(*(-dk))     # eval() looks along -wi
            got[k] = np.array(emitter.eval(si))
        # Tessera: what the map draws in direction l is seen in R_y(a) l, i.e. u + a/360.
        u, v = dir_to_uv(d)
        u = u + rot / 360.0
        u -= np.floor(u)
        want = tessera_lookup(T, u, v)
        # Relative to the direction's largest channel. Mitsuba works in float32:
        # at the sun's edge the radiance changes by ~160 per texel, so rounding
        # of u by ~1e-5 texel moves the result by ~1e-3 there.
        scale = np.maximum(want.max(1, keepdims=True), 1e-3)
        rel = np.abs(got - want) / scale
        worst[rot] = float(rel.max())
        print(f'verify rotation {rot:g}: {len(d)} directions, max difference / radiance '
              f'{rel.max():.2e} (mean {rel.mean():.2e})')
    # The rotation's sign: Mitsuba's rotate([0,1,0], 90) takes +X to -Z.
    r = mi.ScalarTransform4f().rotate([0, 1, 0], 90.0) @ mi.ScalarVector3f(1, 0, 0)
    print('rotate([0,1,0], 90) applied to +X:', [round(float(c), 6) for c in r])
    assert abs(r[2] + 1) < 1e-6, 'rotation sign differs'
    assert max(worst.values()) < 2e-3, 'the maps disagree'


def camera_rays(width, height, sub):
    """World directions of sub x sub stratified rays per pixel, as Tessera's
    Camera::generate_ray makes them (row 0 at the top, +X of the camera to the
    right): (height, width, sub*sub, 3)."""
    m = np.array(camera_matrix()).reshape(4, 4).T
    th = math.tan(0.5 * math.radians(CAMERA_YFOV_DEG))
    off = (np.arange(sub) + 0.5) / sub
    fx = (np.arange(width)[:, None] + off[None, :]).reshape(-1) / width
    fy = (np.arange(height)[:, None] + off[None, :]).reshape(-1) / height
    sx = (2 * fx - 1) * th * width / height
    sy = (1 - 2 * fy) * th
    SX = np.broadcast_to(sx.reshape(1, width, 1, sub), (height, width, sub, sub))
    SY = np.broadcast_to(sy.reshape(height, 1, sub, 1), (height, width, sub, sub))
    d = SX[..., None] * m[:3, 0] + SY[..., None] * m[:3, 1] - m[:3, 2]
    d = d.reshape(height, width, sub * sub, 3)
    return d / np.linalg.norm(d, axis=-1, keepdims=True)


def project(p, width, height):
    """Pixel (column, row), continuous, of world point p."""
    m = np.array(camera_matrix()).reshape(4, 4).T
    q = m[:3, :3].T @ (np.asarray(p, float) - m[:3, 3])
    th = math.tan(0.5 * math.radians(CAMERA_YFOV_DEG))
    sx, sy = q[0] / (-q[2]) / (th * width / height), q[1] / (-q[2]) / th
    return (sx + 1) / 2 * width, (1 - sy) / 2 * height


def patch_mean(img, p, r=1):
    h, w, _ = img.shape
    x, y = project(p, w, h)
    i, j = int(x), int(y)
    return img[j - r:j + r + 1, i - r:i + r + 1].reshape(-1, 3).mean(0)


def check_refs(out_dir):
    """Sanity checks of refs/*.exr; prints one JSON line per reference."""
    eye = np.array(CAMERA_POS)
    T = read_exr(os.path.join(out_dir, 'sky.exr'))
    lum = lambda c: float(np.asarray(c) @ LUMINANCE)
    for name, rot in (('uniform', None), ('sky', 0.0), ('sky-rot90', 90.0)):
        path = os.path.join(out_dir, 'refs', name + '.exr')
        if not os.path.isfile(path):
            continue
        img = read_exr(path)
        h, w, _ = img.shape
        d = camera_rays(w, h, 16)
        # What each camera ray hits first: the true sphere (it encloses the
        # inscribed mesh, so "misses the sphere" is conservative) or the floor.
        oc = eye - np.array(SPHERE_CENTRE)
        b = d @ oc
        disc = b * b - (oc @ oc - SPHERE_RADIUS ** 2)
        hits_sphere = (disc > 0) & (-b - np.sqrt(np.maximum(disc, 0)) > 0)
        t_floor = np.where(d[..., 1] < 0, -eye[1] / np.where(d[..., 1] < 0, d[..., 1], -1), np.inf)
        pf = eye + t_floor[..., None] * d
        hits_floor = np.isfinite(t_floor) & (np.abs(pf[..., 0]) <= FLOOR_HALF) & (np.abs(pf[..., 2]) <= FLOOR_HALF)
        env_px = ~(hits_sphere | hits_floor).any(-1)
        floor_px = (hits_floor & ~hits_sphere).all(-1)
        res = {'ref': name, 'mean_rgb': [round(float(c), 5) for c in img.reshape(-1, 3).mean(0)],
               'env_pixels': int(env_px.sum()), 'floor_pixels': int(floor_px.sum())}
        # Pixels that see only the environment: the footprint mean of the map.
        if rot is None:
            want = np.ones((h, w, 3))
        else:
            u, v = dir_to_uv(d)
            u = u + rot / 360.0
            want = tessera_lookup(T, u - np.floor(u), v).mean(2)
        err = np.abs(img - want)[env_px] / want[env_px]
        res['env_pixels_max_rel_diff'] = float(f'{err.max():.3g}')
        se_path = os.path.join(out_dir, 'refs', name + '.stderr.exr')
        if os.path.isfile(se_path):
            # Where the footprint's radiance varies, the difference in units of
            # the pixel's own standard error should look like N(0, 1).
            se = read_exr(se_path)
            noisy = env_px[..., None] & (se > 0)
            z = ((img - want) / np.where(se > 0, se, 1.0))[noisy]
            res['env_pixels_noisy'] = int(noisy.any(-1).sum())
            if z.size:
                res['env_z_mean_std_maxabs'] = [round(float(z.mean()), 3), round(float(z.std()), 3),
                                               round(float(np.abs(z).max()), 2)]
        if rot is None:
            # An unoccluded floor point under a white sky of 1 has radiance
            # albedo = 0.5; the sphere replaces the sky over its cosine-weighted
            # view factor F = R^2 h / d^3 (h: height of its centre, d: distance),
            # by radiance between 0.5 and 0.9 seen from the floor.
            c = np.array(SPHERE_CENTRE)
            q = pf[floor_px].mean(1)
            dist = np.linalg.norm(q - c, axis=1)
            F = SPHERE_RADIUS ** 2 * c[1] / dist ** 3
            far = F < 0.03
            got = img[floor_px][far, 0]
            lo, hi = 0.5 * (1 - F[far] * 0.5), 0.5 * (1 - F[far] * 0.1)
            res['far_floor_pixels'] = int(far.sum())
            res['far_floor_mean'] = round(float(got.mean()), 5)
            res['far_floor_expected_range'] = [round(float(lo.mean()), 5), round(float(hi.mean()), 5)]
        else:
            # The sphere's shadow: its centre projected along the sun direction
            # onto the floor, against the same point mirrored to the other side.
            a = math.radians(rot)
            Ry = np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])
            sd = Ry @ sun_direction()
            c = np.array(SPHERE_CENTRE)
            shadow = c - sd * c[1] / sd[1]
            mirror = shadow * np.array([-1, 1, 1])
            res['sun_direction'] = [round(float(x), 6) for x in sd]
            res['shadow_point'] = [round(float(x), 3) for x in shadow]
            res['shadow_pixel'] = [round(float(x), 1) for x in project(shadow, w, h)]
            res['shadow_luminance'] = round(lum(patch_mean(img, shadow)), 4)
            res['mirror_point'] = [round(float(x), 3) for x in mirror]
            res['mirror_luminance'] = round(lum(patch_mean(img, mirror)), 4)
            # The sphere's lit side: a point on it facing the sun, and the opposite one
            # (both as seen from the camera: their horizontal parts, on the front half).
            hs = np.array([sd[0], 0.0, 0.0]) / abs(sd[0]) * 0.35
            front = np.array([0.0, 0.0, 0.35])
            p_lit, p_dark = c + hs + front, c - hs + front
            res['sphere_sun_side_luminance'] = round(lum(patch_mean(img, p_lit, 0)), 4)
            res['sphere_far_side_luminance'] = round(lum(patch_mean(img, p_dark, 0)), 4)
            # Floor pixels far from the sphere and out of the sun's penumbra
            # (the sun disk, widened by one texel of interpolation, clears the
            # sphere): radiance = albedo E / pi, E = the map's irradiance on an
            # open floor (the same for any turn about +Y), give or take the
            # sphere's view factor F times the sky (<= 1) or the sphere (<= 2).
            q = pf[floor_px].mean(1)
            to_c = c - q
            dist = np.linalg.norm(to_c, axis=1)
            F = SPHERE_RADIUS ** 2 * c[1] / dist ** 3
            clear = np.arccos(np.clip(to_c @ sd / dist, -1, 1)) > (
                SUN_RADIUS_RAD + math.pi / MAP_H + np.arcsin(SPHERE_RADIUS / dist))
            ok = clear & (F < 0.03)
            e_lum = lum(floor_irradiance(T))
            got = img[floor_px][ok] @ LUMINANCE
            albedo = FLOOR_COLOR[0]
            res['open_floor_pixels'] = int(ok.sum())
            res['open_floor_luminance'] = round(float(got.mean()), 4)
            res['open_floor_expected_range'] = [round(float((albedo * (e_lum / math.pi - F[ok] * 1.0)).mean()), 4),
                                                round(float((albedo * (e_lum / math.pi + F[ok] * 2.0)).mean()), 4)]
        print(json.dumps(res))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('out_dir', nargs='?', default=os.path.join(
        os.path.dirname(os.path.abspath(__file__)), '..', 'scenes', 'env-check'))
    ap.add_argument('--verify', action='store_true',
                    help='check Mitsuba envmap on sky_mitsuba.exr against Tessera\'s lookup of sky.exr')
    ap.add_argument('--check-refs', action='store_true',
                    help='only check the references in OUT_DIR/refs (writes nothing)')
    a = ap.parse_args()
    if a.check_refs:
        check_refs(os.path.normpath(a.out_dir))
        return
    out = os.path.normpath(a.out_dir)
    os.makedirs(out, exist_ok=True)

    sp, st = sphere_mesh()
    fp, ft = floor_mesh()
    check_outward(sp, st, centre=SPHERE_CENTRE)
    check_outward(fp, ft, up=(0, 1, 0))
    meshes = {'floor': (fp, ft, FLOOR_COLOR), 'sphere': (sp, st, SPHERE_COLOR)}
    write_gltf(out, meshes)
    write_mitsuba_twin(out, meshes)

    T = tessera_map()
    write_exr(os.path.join(out, 'sky.exr'), T)
    # Round to float32 first, so sky_mitsuba interpolates the texels Tessera reads.
    write_exr(os.path.join(out, 'sky_mitsuba.exr'), mitsuba_map(T.astype(np.float32).astype(np.float64)))

    e_sky = floor_irradiance(tessera_map(with_sun=False))
    e_all = floor_irradiance(T)
    ratio = float((e_all - e_sky) @ LUMINANCE / (e_sky @ LUMINANCE))
    info = {
        'sphere_triangles': len(st), 'sphere_vertices': len(sp), 'floor_triangles': len(ft),
        'sun_direction': [round(float(c), 6) for c in sun_direction()],
        'sun_texels': int(((T - tessera_map(with_sun=False))[..., 0] > 0).sum()),
        'floor_irradiance_sky': [round(float(c), 4) for c in e_sky],
        'floor_irradiance_sun': [round(float(c), 4) for c in e_all - e_sky],
        'sun_to_sky_luminance_ratio': round(ratio, 3),
        'camera_matrix': [round(c, 6) for c in camera_matrix()],
    }
    print(json.dumps(info))
    if a.verify:
        verify(out)


if __name__ == '__main__':
    main()
