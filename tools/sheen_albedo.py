"""Measure Cycles' sheen albedo and fit the closed form ``luts/sheen.py`` ships:
./dev run tools/sheen_albedo.py [--spp N] [--cell PX] [--out FILE.npy] [--load FILE.npy]

Cycles' microfibre sheen (Zeltner, Burley & Chiang 2022) scales its lobe by an albedo it
tabulates; EEVEE's Principled uses a hand fit that is 30% under it at normal incidence. In a
uniform white world a surface reads its directional albedo, so one Cycles furnace render of flat
quads, one per (N.V, roughness), each tilted to its N.V, gives the table; a cubic-over-cubic in
(roughness, N.V) is fitted to it. Prints the coefficients and the errors of the fit, of the
shipped one and of EEVEE's; writes the measured (N.V, roughness, albedo) rows with --out.
"""

import argparse

import numpy as np
from common import addon_module, quad_albedos

furnace = addon_module("scenes.furnace")
readout = addon_module("scenes.readout")
compat = addon_module("nodes.compat")
sheen = addon_module("luts.sheen")

ROUGHNESS = np.linspace(0.0, 1.0, 21)
NOV = np.concatenate([[0.05, 0.075, 0.1, 0.15], np.linspace(0.2, 1.0, 17)])


def sheen_material(roughness):
    material = compat.new_material(f"Sheen {roughness:.2f}")
    material["cpbr_furnace"] = True
    tree = material.node_tree
    tree.nodes.clear()
    node = tree.nodes.new("ShaderNodeBsdfSheen")
    node.distribution = "MICROFIBER"
    node.inputs["Color"].default_value = (1.0, 1.0, 1.0, 1.0)
    node.inputs["Roughness"].default_value = roughness
    output = tree.nodes.new("ShaderNodeOutputMaterial")
    tree.links.new(node.outputs[0], output.inputs["Surface"])
    return material


def measure(spp, cell_px):
    """(N.V, roughness, albedo): rows N.V, columns roughness (quad_albedos)."""
    albedo = quad_albedos("Sheen albedo", [(f"N.V {NoV:.2f}", sheen_material) for NoV in NOV], ROUGHNESS,
                          spp, cell_px)
    return np.array([(NoV, r, albedo[row, column, 0])
                     for row, NoV in enumerate(NOV) for column, r in enumerate(ROUGHNESS)])


def fit(samples, iterations=400):
    """(P, Q) of ``sheen.albedo`` over sheen.MONOMIALS, Q's constant term 1, minimising the
    squared albedo error (Levenberg-Marquardt from the least-squares polynomial, Q = 1)."""
    NoV, r, a = samples.T
    monomials = sheen.MONOMIALS
    free_q = [m for m in monomials if m != (0, 0)]

    def split(x):
        return dict(zip(monomials, x[:len(monomials)])), dict(zip(free_q, x[len(monomials):])) | {(0, 0): 1.0}

    def residual(x):
        return sheen.albedo(NoV, r, *split(x)) - a
    powers = np.stack([r ** i * NoV ** j for i, j in monomials], axis=1)
    x = np.concatenate([np.linalg.lstsq(powers, a, rcond=None)[0], np.zeros(len(free_q))])
    damping = 1e-3
    for _ in range(iterations):
        f = residual(x)
        steps = 1e-6 * np.maximum(1.0, np.abs(x))
        J = np.stack([(residual(x + np.eye(len(x))[k] * steps[k]) - f) / steps[k] for k in range(len(x))], axis=1)
        H = J.T @ J
        step = np.linalg.solve(H + damping * np.diag(np.diag(H) + 1e-12), -J.T @ f)
        if (residual(x + step) ** 2).sum() < (f ** 2).sum():
            x, damping = x + step, damping * 0.5
        else:
            damping *= 4.0
    return split(x)


def main():
    parser = argparse.ArgumentParser(prog="tools/sheen_albedo.py")
    parser.add_argument("--spp", type=int, default=1024)
    parser.add_argument("--cell", type=int, default=96)
    parser.add_argument("--out", default="", help="write the measured rows here (.npy)")
    parser.add_argument("--load", default="", help="fit rows an earlier run wrote instead of rendering")
    args = parser.parse_args()
    samples = np.load(args.load) if args.load else measure(args.spp, args.cell)
    if args.out:
        np.save(args.out, samples)
    P, Q = fit(samples)
    NoV, r, a = samples.T
    for name, (p, q) in (("fit", (P, Q)), ("shipped", (sheen.P, sheen.Q)), ("EEVEE", (sheen.EEVEE_P, sheen.EEVEE_Q))):
        error = sheen.albedo(NoV, r, p, q) - a
        print(f"{name}: max |error| {np.abs(error).max():.4f}, rms {np.sqrt((error ** 2).mean()):.4f}, "
              f"max relative (albedo > 0.02) {np.abs(error / a)[a > 0.02].max():.3f}")
    print("P =", {m: round(float(c), 6) for m, c in P.items()})
    print("Q =", {m: round(float(c), 6) for m, c in Q.items()})


if __name__ == "__main__":
    main()
