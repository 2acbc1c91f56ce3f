"""The path tracer's Cornell box (`--scene cornell`, examples/render/scenes.rs) in
Mitsuba 3, rendered with its `path` integrator; run by scripts/mitsuba-compare.sh.

Matched settings (ours → Mitsuba's):
- geometry: the five walls of the 2 × 2 × 2 box (open at the front), the 0.5 × 0.5
  light at y = 1.98 with radiance 17 on both faces, a mirror sphere (reflectance 0.95)
  at (−0.45, 0.4, −0.35) and a glass sphere (IOR 1.5 in air, no tint) at (0.45, 0.4, 0.35),
  both of radius 0.4. Mitsuba's area lights emit on one face, so the light is two
  rectangles back to back 10⁻⁴ apart (black, both); its walls are `rectangle`s.
- materials: diffuse RGB reflectances as ours; the mirror a `conductor` with
  `material = none` (reflectance 1) scaled by `specular_reflectance = 0.95`; the glass a
  `dielectric` 1.5/1.0 (exact Fresnel, as ours).
- camera: pinhole at (0, 1, 3.9) looking at (0, 1, 0), up +y, vertical field of view 40°;
  a box pixel filter of one pixel (ours draws the film offset uniformly in the pixel).
- integrator: `path` with max_depth = bounces + 1 (Mitsuba counts path segments: 1 shows
  emitters only; ours counts scattering events, default 64) and rr_depth = 3 (ours starts
  Russian roulette after the third bounce).
- RGB rendering (`llvm_ad_rgb`), no tone mapping: the PFM holds linear radiance.

Prints the render time (the `mi.render` call and its evaluation, after a warm-up render
of 1 spp that compiles and caches the kernels), samples per second, and writes the mean
of `--passes` renders (seeds seed … seed + passes − 1) as a PFM.
"""

import argparse
import os
import struct
import sys
import time

import drjit as dr
import mitsuba as mi


def scene_dict(width, height, spp, sampler, max_depth):
    def rgb(v):
        return {"type": "rgb", "value": v}

    def diffuse(c):
        return {"type": "diffuse", "reflectance": rgb(c)}

    def quad(corner, e0, e1, bsdf, flip=False, emitter=None):
        # Mitsuba's rectangle spans [−1, 1]² in its xy-plane, normal +z; map it onto the
        # parallelogram corner + s·e0 + t·e1 (s, t ∈ [0, 1]) with normal ±(e0 × e1).
        c = [corner[k] + 0.5 * (e0[k] + e1[k]) for k in range(3)]
        n = [e0[1] * e1[2] - e0[2] * e1[1], e0[2] * e1[0] - e0[0] * e1[2], e0[0] * e1[1] - e0[1] * e1[0]]
        if flip:
            n = [-x for x in n]
        m = mi.ScalarTransform4f(
            [
                [0.5 * e0[0], 0.5 * e1[0], n[0], c[0]],
                [0.5 * e0[1], 0.5 * e1[1], n[1], c[1]],
                [0.5 * e0[2], 0.5 * e1[2], n[2], c[2]],
                [0, 0, 0, 1],
            ]
        )
        d = {"type": "rectangle", "to_world": m, "bsdf": bsdf}
        if emitter is not None:
            d["emitter"] = emitter
        return d

    white = [0.725, 0.71, 0.68]
    black = diffuse([0.0, 0.0, 0.0])
    light = {"type": "area", "radiance": rgb([17.0, 17.0, 17.0])}
    # Each face's normal is e0 × e1, flipped where that points out of the box: x × z = −y
    # (the floor flips, the ceiling not), x × y = +z (the back), z × y = −x (the left wall
    # flips, the right not). The light, (−0.25, 1.98, −0.25) + s (0.5, 0, 0) + t (0, 0, 0.5):
    # its lower face, normal −y, then its upper face 10⁻⁴ above.
    return {
        "type": "scene",
        "integrator": {"type": "path", "max_depth": max_depth + 1, "rr_depth": 3},
        "sensor": {
            "type": "perspective",
            "fov": 40.0,
            "fov_axis": "y",
            "to_world": mi.ScalarTransform4f().look_at(origin=[0, 1, 3.9], target=[0, 1, 0], up=[0, 1, 0]),
            "sampler": {"type": sampler, "sample_count": spp},
            "film": {"type": "hdrfilm", "width": width, "height": height, "pixel_format": "rgb", "rfilter": {"type": "box"}},
        },
        "floor": quad([-1, 0, -1], [2, 0, 0], [0, 0, 2], diffuse(white), flip=True),
        "ceiling": quad([-1, 2, -1], [2, 0, 0], [0, 0, 2], diffuse(white)),
        "back": quad([-1, 0, -1], [2, 0, 0], [0, 2, 0], diffuse(white)),
        "left": quad([-1, 0, -1], [0, 0, 2], [0, 2, 0], diffuse([0.63, 0.065, 0.05]), flip=True),
        "right": quad([1, 0, -1], [0, 0, 2], [0, 2, 0], diffuse([0.14, 0.45, 0.091])),
        "light_down": quad([-0.25, 1.98, -0.25], [0.5, 0, 0], [0, 0, 0.5], black, emitter=light),
        "light_up": quad([-0.25, 1.9801, -0.25], [0.5, 0, 0], [0, 0, 0.5], black, flip=True, emitter=light),
        "mirror": {
            "type": "sphere",
            "center": [-0.45, 0.4, -0.35],
            "radius": 0.4,
            "bsdf": {"type": "conductor", "material": "none", "specular_reflectance": rgb([0.95, 0.95, 0.95])},
        },
        "glass": {
            "type": "sphere",
            "center": [0.45, 0.4, 0.35],
            "radius": 0.4,
            "bsdf": {"type": "dielectric", "int_ior": 1.5, "ext_ior": 1.0},
        },
    }


def write_pfm(path, image):
    h, w = image.shape[0], image.shape[1]
    rows = []
    for y in range(h - 1, -1, -1):  # bottom row first
        rows.append(struct.pack("<%df" % (3 * w), *image[y].reshape(-1).tolist()))
    tmp = path + ".part"
    with open(tmp, "wb") as f:
        f.write(b"PF\n%d %d\n-1.0\n" % (w, h))
        f.write(b"".join(rows))
    os.replace(tmp, path)  # whole or not at all


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--width", type=int, default=64)
    p.add_argument("--height", type=int, default=64)
    p.add_argument("--spp", type=int, default=256)
    p.add_argument("--passes", type=int, default=1)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--sampler", default="independent")
    p.add_argument("--max-depth", type=int, default=64)
    p.add_argument("--threads", type=int, default=0, help="0: all cores")
    p.add_argument("--out", required=True)
    a = p.parse_args()
    mi.set_variant("llvm_ad_rgb")
    if a.threads:
        dr.set_thread_count(a.threads)
    scene = mi.load_dict(scene_dict(a.width, a.height, a.spp, a.sampler, a.max_depth))
    dr.eval(mi.render(scene, spp=1, seed=10**6))  # compiles and caches the kernels
    total = None
    start = time.perf_counter()
    for k in range(a.passes):
        img = mi.render(scene, spp=a.spp, seed=a.seed + k)
        dr.eval(img)
        part = img.numpy().astype("float64")
        total = part if total is None else total + part
    secs = time.perf_counter() - start
    image = (total / a.passes).astype("float32")
    write_pfm(a.out, image)
    samples = a.width * a.height * a.spp * a.passes
    print(f"mitsuba {mi.__version__} {a.width}×{a.height}, {a.spp * a.passes} spp ({a.passes} passes), {a.sampler} sampler: {secs:.2f} s, {samples / secs / 1e6:.3f} M samples/s")


if __name__ == "__main__":
    sys.exit(main())
