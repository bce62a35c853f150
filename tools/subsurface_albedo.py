"""Measure Cycles' random-walk subsurface albedo and fit the closed form ``luts/subsurface.py``
ships: ./dev run tools/subsurface_albedo.py [--through] [--spp N] [--out FILE.npy] [--load FILE.npy]

A sphere whose subsurface radius is far below its size (0.001 on the furnace's 0.9) scatters as
a half-space. In a uniform white world EEVEE's subsurface closure reflects its colour; Cycles'
random walk reflects k times it, k the ratio of its subsurface's light to a diffuse's of the same
base colour under the same specular (a sphere of Subsurface Weight 0 beside each row, its light
linear in the base colour: spec + c W). Each channel of a coloured base is one albedo, so six
colours give 18. Rows: Random Walk over roughness x IOR x anisotropy, Random Walk (Skin) over
subsurface IOR x anisotropy; prints the fits' errors and coefficients, writes the measured
(method, albedo, roughness, IOR, subsurface IOR, anisotropy, k) rows with --out.

With --through: the same furnace sphere at radius x scale 0.001-3.2, where light gets through
it, k T measured over the radius (rows with the radius before k T), T fitted over its
half-space row and the absorbed light's tail past RHO_MAX.
"""

import argparse

import numpy as np
from common import addon_module

furnace = addon_module("scenes.furnace")
readout = addon_module("scenes.readout")
subsurface = addon_module("luts.subsurface")

COLOURS = [(0.05, 0.1, 0.2), (0.3, 0.4, 0.5), (0.6, 0.7, 0.8), (0.85, 0.9, 0.95), (1.0, 0.975, 0.925),
           (0.025, 0.25, 0.45)]
HALF_SPACE_RADIUS = 0.001


def grid_rows(method, iors=(1.0, 1.3, 1.6, 2.2)):
    """(roughness, IOR, subsurface IOR, anisotropy or None for the diffuse reference) per row."""
    if method == "RANDOM_WALK":
        return [(r, ior, 1.4, g) for ior in iors for r in (0.0, 0.25, 0.5, 0.75, 1.0)
                for g in (None, 0.0, 0.45, 0.9)]
    return [(0.5, 1.5, 1.4, None)] + [(0.5, 1.5, sior, g) for sior in (1.2, 1.4, 1.6) for g in (0.0, 0.45, 0.9)]


def material_for(method, row, radius=HALF_SPACE_RADIUS):
    roughness, ior, subsurface_ior, anisotropy = row

    def make(column):
        inputs = {"Base Color": (*COLOURS[int(column)], 1.0), "IOR": ior,
                  "Subsurface Weight": 0.0 if anisotropy is None else 1.0,
                  "Subsurface Radius": (radius,) * 3, "Subsurface Scale": 1.0,
                  "Subsurface Anisotropy": anisotropy or 0.0}
        material = furnace.principled_material(f"Subsurface {row} {radius} {column}", inputs, roughness, "MULTI_GGX")
        principled = next(n for n in material.node_tree.nodes if n.bl_idname == "ShaderNodeBsdfPrincipled")
        principled.subsurface_method = method
        if method == "RANDOM_WALK_SKIN":  # the only walk that reads it (5.x shows it only then)
            principled.inputs["Subsurface IOR"].default_value = subsurface_ior
        return material
    return make


def measure(method, spp, iors):
    rows = grid_rows(method, iors)
    scene, grid = furnace.build_scene(f"Subsurface {method}", [(str(row), material_for(method, row)) for row in rows],
                                      list(range(len(COLOURS))), cell_px=48)
    means = readout.disc_means(furnace.render(scene, "CYCLES", spp), grid).reshape(len(rows), -1)
    furnace.remove_scene(scene)
    A = np.array(COLOURS).reshape(-1)
    samples = []
    for row, light in zip(rows, means):
        roughness, ior, subsurface_ior, anisotropy = row
        if anisotropy is None:
            diffuse = light
            continue
        k = walk_ratio(light, diffuse, A)
        samples += [(subsurface.METHODS.index(method), a, roughness, ior, subsurface_ior, anisotropy, kv) for a, kv in zip(A, k)]
    return np.array(samples)


def walk_ratio(light, diffuse, A):
    """k: a walk's light over a diffuse's of the same base colours ``A`` under the same specular,
    the diffuse's light ``diffuse`` being spec + A W."""
    W, spec = np.polyfit(A, diffuse, 1)
    return (light - spec) / (W * A)


THROUGH_RADII = (0.001, 0.003, 0.006, 0.0125, 0.025, 0.05, 0.1, 0.2, 0.4, 0.8, 1.6, 3.2)


def measure_through(method, spp, rows=((0.5, 1.5, 1.4, 0.0), (0.5, 1.5, 1.4, 0.45), (0.5, 1.5, 1.4, 0.9),
                                       (0.0, 2.2, 1.4, 0.0), (1.0, 1.3, 1.4, 0.0))):
    """k T over the radius on the furnace's sphere: rows (method, albedo, roughness, IOR,
    subsurface IOR, anisotropy, radius, k T), beside a diffuse reference per specular."""
    references = sorted({(r, ior, sior, None) for r, ior, sior, _ in rows})
    grid_rows = [(str(row), material_for(method, row)) for row in references]
    grid_rows += [(f"{row} {radius}", material_for(method, row, radius)) for row in rows for radius in THROUGH_RADII]
    scene, grid = furnace.build_scene(f"Subsurface through {method}", grid_rows, list(range(len(COLOURS))), cell_px=48)
    means = readout.disc_means(furnace.render(scene, "CYCLES", spp), grid).reshape(len(grid_rows), -1)
    furnace.remove_scene(scene)
    A = np.array(COLOURS).reshape(-1)
    diffuse = {row[:3]: light for row, light in zip(references, means)}
    samples = []
    lights = iter(means[len(references):])
    for row in rows:
        for radius in THROUGH_RADII:
            k = walk_ratio(next(lights), diffuse[row[:3]], A)
            samples += [(subsurface.METHODS.index(method), a, *row, radius, kv) for a, kv in zip(A, k)]
    return np.array(samples)


def through_variables(rows, method):
    """(A, stretched rho, measured k T, the measured half-space k) of k T rows (method, albedo,
    roughness, IOR, subsurface IOR, anisotropy, radius, k T), k from each row's smallest radius."""
    A, g, radius, kT = rows[:, 1], rows[:, 5], rows[:, 6], rows[:, 7]
    keys = [tuple(r) for r in rows[:, 1:6]]
    half = {key: v for key, v, r in zip(keys, kT, radius) if r == radius.min()}
    return A, radius / furnace.RADIUS * subsurface.stretch(g, method), kT, np.array([half[key] for key in keys])


def fit_through(rows, method):
    """T's least-squares coefficients (``subsurface.through``) over measured k T rows:
    anisotropy 0 and 0.45, rho up to RHO_MAX, albedos from 0.05 and below 1 after the clamp."""
    A, rho, kT, k = through_variables(rows, method)
    used = (rho <= subsurface.RHO_MAX) & (A >= 0.05) & (rows[:, 5] <= 0.45) & (kT * A < 1.0)
    coefficients = np.linalg.lstsq(subsurface.through_powers(rho[used], A[used]), kT[used] / k[used] - 1.0,
                                   rcond=None)[0]
    return np.round(coefficients.reshape(3, -1), 5)


def fit_tail(rows, method, through_coefficients):
    """The absorbed tail's coefficients (``subsurface.absorbed_tail``) past RHO_MAX, every
    anisotropy, albedos from 0.1 whose walk does not reflect everything. With a_c the albedo at
    RHO_MAX (the measured k times T) and x = rho P(w, A), the measured albedo a satisfies
    (1 - a) x(rho) - (1 - a_c) x(RHO_MAX) = a - a_c, linear in P's coefficients: solved by least
    squares weighted to the albedo's relative error, 1 / ((1 + x) a), x from the previous pass."""
    A, rho, kT, k = through_variables(rows, method)
    albedo = kT * A
    used = (rho > subsurface.RHO_MAX) & (A >= 0.1) & (albedo < 0.995)
    A, rho, albedo = A[used], rho[used], albedo[used]
    a_c = np.minimum(k[used] * A * subsurface.through(rho, A, method, through_coefficients), 1.0)
    equations = ((1.0 - albedo) * rho)[:, None] * subsurface.tail_powers(rho, A) \
        - ((1.0 - a_c) * subsurface.RHO_MAX)[:, None] * subsurface.tail_powers(subsurface.RHO_MAX, A)
    x = rho
    for _ in range(4):
        weight = 1.0 / ((1.0 + x) * albedo)
        coefficients = np.linalg.lstsq(equations * weight[:, None], (albedo - a_c) * weight, rcond=None)[0]
        x = rho * np.maximum(subsurface.tail_powers(rho, A) @ coefficients, 0.0)
    return np.round(coefficients.reshape(2, -1), 5)


def report_through(rows, method, through_coefficients, tail_coefficients):
    """The model's largest relative error against Cycles' albedo, albedos from 0.2, per
    anisotropy: over radius x scale 0.005-0.1 on the 0.9 sphere, and past RHO_MAX up to 0.8."""
    A, roughness, ior, g, radius, kT = (rows[:, i] for i in (1, 2, 3, 5, 6, 7))
    model = subsurface.object_ratio(A, roughness, ior, g, radius, 2.0 * furnace.RADIUS, method,
                                    through_coefficients, tail_coefficients)
    error = np.abs(model / kT - 1.0)
    rho = radius / furnace.RADIUS * subsurface.stretch(g, method)
    eevee = np.abs(1.0 / kT - 1.0)
    for anisotropy in np.unique(g):
        bright = (A >= 0.2) & (g == anisotropy)
        band = bright & (radius >= 0.005) & (radius <= 0.1)
        past = bright & (rho > subsurface.RHO_MAX) & (radius <= 0.8)
        print(f"{method} g {anisotropy:.2f}: max |error| {error[band].max():.4f} (EEVEE's A {eevee[band].max():.4f}), "
              f"past RHO_MAX to radius 0.8: {error[past].max():.4f} (EEVEE's A {eevee[past].max():.4f})")


def arguments(rows):
    """``subsurface.ratio``'s (A, roughness, IOR, anisotropy) of measured rows."""
    return rows[:, 1], rows[:, 2], rows[:, 3], rows[:, 5]


def fit(rows, method):
    """Least-squares coefficients of ``subsurface.ratio``'s polynomial, albedos below 0.05 left
    out (their light is within the noise), rounded as shipped."""
    used = rows[rows[:, 1] >= 0.05]
    coefficients = np.linalg.lstsq(subsurface.powers(*arguments(used), method), used[:, 6], rcond=None)[0]
    return np.round(coefficients.reshape(subsurface.A_DEGREE + 1, -1), 5)


def main():
    parser = argparse.ArgumentParser(prog="tools/subsurface_albedo.py")
    parser.add_argument("--spp", type=int, default=256)
    parser.add_argument("--out", default="", help="write the measured rows here (.npy)")
    parser.add_argument("--load", default="", help="fit rows an earlier run wrote instead of rendering")
    parser.add_argument("--iors", type=float, nargs="+", default=[1.0, 1.3, 1.6, 2.2], help="the random walk's IORs")
    parser.add_argument("--methods", nargs="+", default=list(subsurface.METHODS), choices=subsurface.METHODS)
    parser.add_argument("--through", action="store_true", help="measure (or --load) and fit T, the light through "
                        "the object, over the radius instead of the half-space's k")
    args = parser.parse_args()
    measured = measure_through if args.through else lambda m, spp: measure(m, spp, args.iors)
    samples = np.load(args.load) if args.load else np.concatenate([measured(m, args.spp) for m in args.methods])
    if args.out:
        np.save(args.out, samples)
    for index, method in enumerate(subsurface.METHODS):
        if args.through:
            rows = samples[samples[:, 0] == index]
            through = fit_through(rows, method)
            tail = fit_tail(rows, method, through)
            for name, coefficients in (("fit", (through, tail)),
                                       ("shipped", (subsurface.THROUGH[method], subsurface.TAIL[method]))):
                print(name, end=": ")
                report_through(rows, method, *coefficients)
            print(f"{method} = T {through.tolist()}, tail {tail.tolist()}")
            continue
        rows = samples[(samples[:, 0] == index) & (samples[:, 1] >= 0.05)]
        coefficients = fit(rows, method)
        for name, c in (("fit", coefficients), ("shipped", subsurface.COEFFICIENTS[method])):
            error = subsurface.ratio(*arguments(rows), method, c) - rows[:, 6]
            bright = rows[:, 1] >= 0.2
            print(f"{method} {name}: max |error| {np.abs(error).max():.4f} (albedo >= 0.2: "
                  f"{np.abs(error[bright]).max():.4f}), rms {np.sqrt((error ** 2).mean()):.4f}")
        print(f"{method} =", coefficients.tolist())


if __name__ == "__main__":
    main()
