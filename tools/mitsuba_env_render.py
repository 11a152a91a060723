#!/usr/bin/env python3
"""Renders a scene lit by an environment with Mitsuba 3 (an independent peer renderer).

SCENE_DIR holds one PLY per object and scene.json (colours, radiance, camera),
as for tools/mitsuba_render.py in shared/, e.g. scenes/env-check/mitsuba (made
by tools/make_env_check_scene.py); --scene-json names another such file there
(scenes/open-bunny/mitsuba/scene-metal.json, tools/make_open_scenes.py). An
object's optional `bsdf` is a Mitsuba BSDF dict used in place of the diffuse
`color`. The camera entry `_camera` has `position`,
`yfov_deg` and optionally `look_at` (default the origin), with +Y up.

The environment:
  --env none               no environment emitter: escaped rays carry nothing (a
                           black `constant` would still take a share of the
                           emitter samples)
  --env uniform:R,G,B      Mitsuba `constant` emitter, radiance (R, G, B)
  --env map:FILE.exr       Mitsuba `envmap` emitter, `scale` = --strength and
                           to_world = rotation about +Y by --rotation-deg A
                           (mi.ScalarTransform4f().rotate([0, 1, 0], A), which
                           takes +X to -Z for A = 90, as Tessera's rotation_deg).
FILE must be on Mitsuba's texel grid (rows at v = j/(H-1)), not Tessera's
(rows at texel centres): see tools/make_env_check_scene.py for the resampling.

Usage: mitsuba_env_render.py SCENE_DIR OUT.exr --env SPEC [--scene-json scene.json] [--rotation-deg 0]
       [--strength 1] [--width 96] [--height 96] [--spp 1024] [--depth 10]
       [--variant scalar_rgb] [--threads 0] [--seed 0] [--passes 1] [--stderr-out SE.exr]
--threads N pins the process to N cores (the first it may use): Mitsuba's
scalar thread pool does not obey a thread count alone.
--depth is the project's convention (number of scattering events, next-event
estimation at every one of them); Mitsuba's max_depth is that plus one; no
Russian roulette. Box pixel filter.
--passes K renders K independent images of spp/K samples (seeds seed .. seed+K-1)
and writes their mean; the spread between them estimates each pixel's
standard error (written by --stderr-out, summarised in the JSON).
Prints one JSON line: {"command" (as run), "variant", "mitsuba", "spp", "passes", "seconds" (render
only), "mean_rgb"} and, with passes > 1, "pixel_stderr_mean_rgb" (the mean over
pixels of the standard error), "pixel_rel_stderr_median" and "..._p99" (relative
to the pixel's value, over pixels and channels).
"""
import argparse, json, os, shlex, sys, time
import mitsuba as mi


def environment(spec, rotation_deg, strength):
    if spec == 'none':
        return None
    kind, _, arg = spec.partition(':')
    if kind == 'uniform':
        rgb = [float(x) for x in arg.split(',')]
        if len(rgb) != 3:
            raise SystemExit('--env uniform:R,G,B needs three numbers')
        if rotation_deg or strength != 1.0:
            raise SystemExit('--rotation-deg and --strength are for --env map:')
        return {'type': 'constant', 'radiance': {'type': 'rgb', 'value': rgb}}
    if kind == 'map':
        if not os.path.isfile(arg):
            raise SystemExit(f'no map file {arg!r}')
        return {'type': 'envmap', 'filename': os.path.abspath(arg), 'scale': strength,
                'to_world': mi.ScalarTransform4f().rotate([0, 1, 0], rotation_deg)}
    raise SystemExit(f'--env: expected none, uniform:R,G,B or map:FILE, got {spec!r}')


ap = argparse.ArgumentParser()
ap.add_argument('scene_dir'); ap.add_argument('out')
ap.add_argument('--env', required=True)
ap.add_argument('--scene-json', default='scene.json')
ap.add_argument('--rotation-deg', type=float, default=0.0)
ap.add_argument('--strength', type=float, default=1.0)
ap.add_argument('--width', type=int, default=96)
ap.add_argument('--height', type=int, default=96)
ap.add_argument('--spp', type=int, default=1024)
ap.add_argument('--depth', type=int, default=10)
ap.add_argument('--variant', default='scalar_rgb')
ap.add_argument('--threads', type=int, default=0)
ap.add_argument('--seed', type=int, default=0)
ap.add_argument('--passes', type=int, default=1,
                help='split --spp into this many renders with seeds seed, seed+1, ...; OUT is their mean')
ap.add_argument('--stderr-out', help='with --passes > 1: write each pixel\'s standard error (EXR)')
a = ap.parse_args()

mi.set_variant(a.variant)
if a.threads:
    # Mitsuba's scalar variants keep a pool of worker threads whatever the
    # thread count says; only the affinity bounds the cores it uses.
    allowed = sorted(os.sched_getaffinity(0))
    os.sched_setaffinity(0, allowed[:a.threads])
    mi.set_log_level(mi.LogLevel.Warn)
    try:
        import drjit as dr
        dr.set_thread_count(a.threads)
    except Exception:
        pass

meta = json.load(open(os.path.join(a.scene_dir, a.scene_json)))
cam = meta.pop('_camera')
scene = {'type': 'scene',
         'integrator': {'type': 'path', 'max_depth': a.depth + 1, 'rr_depth': 1000},
         'sensor': {'type': 'perspective', 'fov': cam['yfov_deg'], 'fov_axis': 'y',
                    'to_world': mi.ScalarTransform4f().look_at(
                        origin=cam['position'], target=cam.get('look_at', [0, 0, 0]), up=[0, 1, 0]),
                    'sampler': {'type': 'independent', 'sample_count': a.spp, 'seed': a.seed},
                    'film': {'type': 'hdrfilm', 'width': a.width, 'height': a.height,
                             'rfilter': {'type': 'box'}, 'pixel_format': 'rgb'}}}
env = environment(a.env, a.rotation_deg, a.strength)
if env is not None:
    scene['environment'] = env
for name, m in meta.items():
    shape = {'type': 'ply', 'filename': os.path.join(a.scene_dir, name + '.ply'),
             'face_normals': True,
             'bsdf': m.get('bsdf', {'type': 'diffuse', 'reflectance': {'type': 'rgb', 'value': m['color']}})}
    if 'radiance' in m:
        shape['emitter'] = {'type': 'area', 'radiance': {'type': 'rgb', 'value': m['radiance']}}
    scene[name] = shape

sc = mi.load_dict(scene)
if a.spp % a.passes:
    raise SystemExit('--spp must be a multiple of --passes')
import numpy as np
passes = []
t0 = time.perf_counter()
for k in range(a.passes):
    img = mi.render(sc, spp=a.spp // a.passes, seed=a.seed + k)
    if hasattr(img, 'numpy'):
        import drjit as dr
        dr.eval(img)
    passes.append(np.array(img.numpy() if hasattr(img, 'numpy') else img, dtype=np.float64))
dt = time.perf_counter() - t0
if a.threads:
    import drjit as dr
    dr.set_thread_count(os.cpu_count() or 1)  # a 1-thread pool deadlocks the bitmap writer
stack = np.stack(passes)
mean = stack.mean(0)
mi.Bitmap(mean.astype(np.float32)).write(a.out)
out = {'command': shlex.join(['tools/mitsuba_env_render.py', *sys.argv[1:]]),
       'variant': a.variant, 'mitsuba': mi.MI_VERSION, 'spp': a.spp, 'passes': a.passes,
       'seconds': round(dt, 3), 'mean_rgb': [round(float(x), 6) for x in mean.reshape(-1, 3).mean(0)]}
if a.passes > 1:
    # Standard error of each pixel's mean, from the spread of the passes.
    se = stack.std(0, ddof=1) / np.sqrt(a.passes)
    if a.stderr_out:
        mi.Bitmap(se.astype(np.float32)).write(a.stderr_out)
    rel = se / np.maximum(mean, 1e-6)
    out['pixel_stderr_mean_rgb'] = [round(float(x), 6) for x in se.reshape(-1, 3).mean(0)]
    out['pixel_rel_stderr_median'] = round(float(np.median(rel)), 6)
    out['pixel_rel_stderr_p99'] = round(float(np.quantile(rel, 0.99)), 6)
print(json.dumps(out), flush=True)
os._exit(0)  # after set_thread_count the thread pool can hang the interpreter's exit
