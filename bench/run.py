"""./dev bench [--quick] [--out DIR]: what accuracy costs in time.

Writes docs/accuracy-vs-time.md (tables) and docs/images/bench_*.png (plots). Timed
comparisons run back to back in this one process (the variant costs in fresh ones); every
figure is also given as a ratio.
"""

import argparse
import os
import platform
import sys
import time
import tracemalloc

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools"))  # the measuring scripts and their common module

import luts  # noqa: E402
from luts import integrals, table as lut_table  # noqa: E402
import graphs  # noqa: E402
import methods  # noqa: E402
import variant_cost  # noqa: E402
from common import SKY_SUN_ROTATION, addon_module  # noqa: E402


def reference(NoV, roughness, samples, seed):
    """E by visible-normal sampling over jittered random strata (not the Hammersley set)."""
    side = int(np.sqrt(samples))
    rng = np.random.default_rng(seed)
    i, j = np.meshgrid(np.arange(side), np.arange(side))
    u = ((i + rng.random(i.shape)) / side).ravel(), ((j + rng.random(j.shape)) / side).ravel()
    saved = integrals.hammersley
    integrals.hammersley = lambda count: u
    try:
        return methods.vndf_hammersley(NoV, roughness, side * side)
    finally:
        integrals.hammersley = saved


def eavg_of(E_rows, NoV_nodes, weights):
    return 2.0 * np.sum(E_rows * NoV_nodes * weights, axis=-1)


class Axes:
    """A table parametrization: x(N.V) and y(roughness) in [0, 1], grid nodes on the edges."""

    def __init__(self, name, nov_sqrt, rough_sqrt):
        self.name, self.nov_sqrt, self.rough_sqrt = name, nov_sqrt, rough_sqrt

    def nodes(self, n):
        x = np.linspace(0.0, 1.0, n)
        x_min = np.sqrt(luts.NOV_MIN) if self.nov_sqrt else luts.NOV_MIN
        nov = (x_min + x * (1 - x_min)) ** (2 if self.nov_sqrt else 1)
        return nov, x ** 2 if self.rough_sqrt else x

    def lookup(self, grid, NoV, roughness):
        n = grid.shape[1]
        x_min = np.sqrt(luts.NOV_MIN) if self.nov_sqrt else luts.NOV_MIN
        x = ((np.sqrt(NoV) if self.nov_sqrt else NoV) - x_min) / (1 - x_min)
        y = np.sqrt(roughness) if self.rough_sqrt else roughness
        fx, fy = np.clip(x, 0, 1) * (n - 1), np.clip(y, 0, 1) * (grid.shape[0] - 1)
        i, j = np.minimum(fx.astype(int), n - 2), np.minimum(fy.astype(int), grid.shape[0] - 2)
        tx, ty = fx - i, fy - j
        return ((grid[j, i] * (1 - tx) + grid[j, i + 1] * tx) * (1 - ty)
                + (grid[j + 1, i] * (1 - tx) + grid[j + 1, i + 1] * tx) * ty)


SHIPPED_AXES = Axes("sqrt N.V, sqrt roughness (shipped)", True, True)
AXES = [Axes("N.V, roughness", False, False), Axes("sqrt N.V, roughness", True, False), SHIPPED_AXES]


def bake_study(quick):
    NoV = np.linspace(0.02, 1.0, 25 if quick else 50)
    rough = np.linspace(0.0, 1.0, 11 if quick else 21)
    ref_samples = 1 << (14 if quick else 16)
    t = time.perf_counter()
    ref = reference(NoV, rough, ref_samples, 1)
    ref_error = np.abs(ref - reference(NoV, rough, ref_samples, 2)).max()
    ref_seconds = time.perf_counter() - t
    x, w = np.polynomial.legendre.leggauss(24)
    gl_mu, gl_w = 0.5 * (x + 1), 0.5 * w
    ref_eavg = eavg_of(reference(gl_mu, rough, ref_samples, 3), gl_mu, gl_w)
    rows = []
    samples_list = [16, 64, 256, 1024, 4096] if quick else [16, 64, 256, 1024, 4096, 16384, 65536]
    resolutions = [16, 32, 64] if quick else [16, 32, 64, 128]
    for method, estimate in methods.METHODS.items():
        for resolution in resolutions:
            for samples in samples_list:
                if method != "VNDF + Hammersley (shipped)" and (samples > 4096 or resolution > 64):
                    continue  # per-point loops: slow and, as the table shows, not worth it
                rows.append(bake_row(method, estimate, SHIPPED_AXES, resolution, samples,
                                     NoV, rough, ref, gl_mu, gl_w, ref_eavg))
    for axes in AXES[:-1]:
        rows.append(bake_row("VNDF + Hammersley (shipped)", methods.vndf_hammersley, axes, 64, 1024,
                             NoV, rough, ref, gl_mu, gl_w, ref_eavg))
    return rows, {"samples": ref_samples, "self_error": ref_error, "seconds": ref_seconds,
                  "points": (len(rough), len(NoV))}


def bake_row(method, estimate, axes, resolution, samples, NoV, rough, ref, gl_mu, gl_w, ref_eavg):
    nov_nodes, rough_nodes = axes.nodes(resolution)
    tracemalloc.start()
    start = time.perf_counter()
    grid = estimate(nov_nodes, rough_nodes, samples)
    seconds = time.perf_counter() - start
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    M, R = np.meshgrid(NoV, rough)
    error = np.abs(axes.lookup(grid, M, R) - ref)
    GM, GR = np.meshgrid(gl_mu, rough)
    eavg_error = np.abs(eavg_of(axes.lookup(grid, GM, GR), gl_mu, gl_w) - ref_eavg)
    return {"method": method, "axes": axes.name, "resolution": resolution, "samples": samples,
            "seconds": seconds, "peak_mb": peak / 2**20, "max": error.max(), "mean": error.mean(),
            "eavg_max": eavg_error.max()}


def full_table_study(quick):
    """The whole shipped layout (A, B, E_eevee, Eavg and 16 IOR slices), as `python -m luts`."""
    out = []
    for samples in ([256, 1024] if quick else [256, 1024, 4096, 8192]):
        table = luts.bake(samples=samples)
        out.append({"samples": samples, "seconds": table.bake_seconds})
    return out


def storage_study(tmp):
    import OpenEXR
    shipped = luts.load()
    out = []
    for name, dtype in (("float32", np.float32), ("float16", np.float16)):
        path = os.path.join(tmp, f"{name}.exr")
        header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
        with OpenEXR.File(header, {"RGBA": shipped.rgba[::-1].astype(dtype)}) as f:
            f.write(path)
        with OpenEXR.File(path) as f:
            back = f.channels()["RGBA"].pixels[::-1].astype(np.float32)
        table = lut_table.Table(back, shipped.metadata)
        M, R = np.meshgrid(np.linspace(0.02, 1, 50), np.linspace(0, 1, 21))
        error = np.abs(table.ess(M, R) - shipped.ess(M, R)).max()
        out.append({"storage": name, "bytes": os.path.getsize(path), "lookup_change": error})
    return out


def write_report(path, bake_rows, ref, storage, blender_rows, quick, full):
    lines = ["# Accuracy against time", "",
             f"`./dev bench{' --quick' if quick else ''}` on {platform.processor() or platform.machine()}, "
             f"{os.cpu_count()} cores, Python {platform.python_version()}, numpy {np.__version__}"
             + f", Blender {blender_rows['version']}.", "",
             "## 1. LUT bake", "",
             f"Error of E as the node samples it (bilinear) over {ref['points'][1]} N.V values in "
             f"[0.02, 1] x {ref['points'][0]} roughness values in [0, 1], against a reference: the "
             f"visible-normal integral on {ref['samples']} jittered random points per point "
             f"(two seeds differ by at most {ref['self_error']:.1e}; {ref['seconds']:.1f} s). "
             "Eavg against a 24-node Gauss-Legendre quadrature of the reference.", "",
             "![Pareto](images/bench_pareto.png)", "",
             "| method | axes | res | samples | bake s | ratio to shipped | peak MB | max E err | mean E err | max Eavg err |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    shipped = next(r for r in bake_rows if r["method"].endswith("(shipped)") and r["resolution"] == 64
                   and r["samples"] == 1024 and r["axes"] == SHIPPED_AXES.name)
    for r in bake_rows:
        lines.append(f"| {r['method']} | {r['axes']} | {r['resolution']} | {r['samples']} | {r['seconds']:.3f} | "
                     f"{r['seconds'] / shipped['seconds']:.2f} | {r['peak_mb']:.1f} | {r['max']:.1e} | "
                     f"{r['mean']:.1e} | {r['eavg_max']:.1e} |")
    lines += ["", "The 'ratio' column is against VNDF + Hammersley, 64 x 64, 1024 samples (E channel only).", "",
              "The whole shipped table (A, B, E_eevee, Eavg, 16 IOR slices of the dielectric Fresnel) with "
              "`luts.bake(samples=N)`:", "", "| samples | bake s |", "|---|---|"]
    lines += [f"| {f['samples']} | {f['seconds']:.1f} |" for f in full]
    lines += ["",
              "## 2. Storage and lookup", "", "| storage | file bytes (= packed bytes) | max change of E lookups |",
              "|---|---|---|"]
    lines += [f"| {s['storage']} | {s['bytes']} | {s['lookup_change']:.1e} |" for s in storage]
    lines += ["", "## 3. Compensation variants (EEVEE)", "",
              "Furnace and parity error: max per-channel relative error over the six parity materials, roughness 0-1, "
              "both bands, against Cycles' Multiscatter GGX of the same row. Render time: best of three renders "
              "after the first; compilation = first render minus that (EEVEE shares compiled shaders "
              "between materials of the same node code in one process, so later rows can read low).", "",
              "| variant | max error | mean error | render s | ratio | compile s | group nodes |", "|---|---|---|---|---|---|---|"]
    base = blender_rows["variants"][0]["render"]
    for v in blender_rows["variants"]:
        lines.append(f"| {v['name']} | {100 * v['max']:.2f}% | {100 * v['mean']:.2f}% | {v['render']:.2f} | "
                     f"{v['render'] / base:.2f} | {v['compile']:.1f} | {v['nodes']} |")
    lines += ["", "## 4. Engines", "", f"Against Cycles at {blender_rows['reference_samples']} samples "
              "(Principled Multiscatter GGX rows), max per-channel relative error of band means.", "",
              "| engine | samples | render s | max error |", "|---|---|---|---|"]
    lines += [f"| {e['engine']} | {e['samples']} | {e['seconds']:.2f} | {100 * e['error']:.2f}% |"
              for e in blender_rows["engines"]]
    c = blender_rows["conversion"]
    lines += ["", "## 5. Converting", "",
              f"A file of {c['materials']} materials ({c['nodes']} nodes; a quarter each: a textured Principled, "
              "a Mix/Add chain of three Principled, a shared library group of two, that group nested in another "
              "taking a shader from a Principled), all converted in one call, then all restored:", "",
              "| step | seconds | per material |", "|---|---|---|",
              f"| convert ({c['converted']} converted) | {c['convert']:.2f} | {1000 * c['convert'] / c['materials']:.1f} ms |",
              f"| restore (identical trees: {'yes' if c['identical'] else 'NO'}) | {c['restore']:.2f} | "
              f"{1000 * c['restore'] / c['materials']:.1f} ms |", "",
              f"Property-based graphs (tests/blender/test_graphs.py, Hypothesis): {c['examples']} random graphs "
              f"converted, checked and restored in {c['graphs']:.0f} s, "
              f"{'none failed' if c['graphs_passed'] else 'FAILURES: see the bench output'} "
              "(CI draws 200 on 5.3, 50 on each older release)."]
    lines += ["", "## 6. Matched lighting", "",
              "`Match Cycles Lighting` under Blender's shipped HDRIs and a Sky Texture (multiple scattering, sun "
              "20 deg up, ahead of the grid's camera, to its side and behind it): six materials x six "
              "roughness values, spheres that see only the world, each sphere's light averaged over its "
              "disc, against Cycles' Multiscatter GGX (EEVEE 16 samples). Render time: "
              "the second EEVEE render of the grid (the first extracts the sun and fills the probe).", "",
              "| world | defaults, node: mean / max | matched, node | matched, built-in | render s defaults | "
              "render s matched | ratio | Cycles: max pixel change |", "|---|---|---|---|---|---|---|---|"]
    for r in blender_rows["lighting"]:
        s = r["seconds"]
        lines.append(f"| {r['world']} | {100 * r['default NODE']['mean']:.2f}% / {100 * r['default NODE']['max']:.1f}% | "
                     f"{100 * r['matched NODE']['mean']:.2f}% / {100 * r['matched NODE']['max']:.1f}% | "
                     f"{100 * r['matched MULTI_GGX']['mean']:.2f}% / {100 * r['matched MULTI_GGX']['max']:.1f}% | "
                     f"{s['default']:.2f} | {s['matched']:.2f} | {s['matched'] / s['default']:.2f} | "
                     f"{r['cycles_unchanged']:.1e} |")
    lines += ["", "## 7. What each group variant costs (EEVEE)", "",
              "tools/variant_cost.py: per variant and world, two fresh processes (built-in first, then node "
              "first), 30 spheres (6 colours x 5 roughness values, 128-pixel cells, EEVEE 4 samples), the "
              "built-in Principled BSDF (Multiscatter GGX) and the same spheres converted, rendered by turns "
              "seven times after a first render each. First render: material shader compilation included "
              "(EEVEE's own shaders were compiled by a warm-up render).", "", variant_cost.HEADER]
    lines += [variant_cost.table_row(row) for row in blender_rows["variant_cost"]]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def pareto_plot(path, rows):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=110)
    for method in methods.METHODS:
        pts = [r for r in rows if r["method"] == method and r["axes"] == SHIPPED_AXES.name]
        ax.scatter([r["seconds"] for r in pts], [r["max"] for r in pts], label=method, s=18)
    ax.set_xscale("log"), ax.set_yscale("log")
    ax.set_xlabel("bake time of E, seconds"), ax.set_ylabel("max |E error| as the node samples it")
    ax.axhline(2e-3, color="grey", lw=0.8, ls="--"), ax.text(ax.get_xlim()[0], 2.2e-3, " target 2e-3", fontsize=8)
    ax.legend(fontsize=8), ax.grid(True, which="both", lw=0.3)
    fig.tight_layout()
    fig.savefig(path)


def blender_study(quick):
    import bpy
    measure = addon_module("scenes.measure")
    furnace = addon_module("scenes.furnace")
    presets = ["Gold", "Copper", "White metal", "White dielectric", "Grey dielectric", "Red dielectric"]
    roughness = [0.0, 0.25, 0.5, 0.75, 1.0] if quick else [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]
    cycles = measure.measure(presets, ["MULTI_GGX"], roughness, cycles_samples=64 if quick else 256,
                             engines=("CYCLES",))
    reference = cycles.means["CYCLES"]
    variants = []
    for name, mode, variant, compensation in (("EEVEE built-in Multiscatter GGX", "MULTI_GGX", None, None),
                                              ("Compensated PBR, Kulla-Conty", "NODE", "KULLA_CONTY", 1.0),
                                              ("Compensated PBR, article's fast", "NODE", "ARTICLE", 1.0),
                                              ("Compensated PBR, Compensation 0", "NODE", "KULLA_CONTY", 0.0)):
        def material_for(preset, r, mode=mode, variant=variant, compensation=compensation):
            m = furnace.principled_material(f"b {name} {preset} {r}", furnace.PRESETS[preset], r, mode,
                                            variant or "KULLA_CONTY")
            for node in m.node_tree.nodes:
                if node.bl_idname == "ShaderNodeGroup" and compensation is not None:
                    node.inputs["Compensation"].default_value = compensation
            return m
        rows = [(p, (lambda p: lambda r: material_for(p, r))(p)) for p in presets]
        scene, grid = furnace.build_scene(f"bench {name}", rows, roughness)
        start = time.perf_counter()
        furnace.render(scene, "EEVEE", 4)
        first = time.perf_counter() - start
        second = float("inf")
        for _ in range(3):  # best of three after the compiling render
            start = time.perf_counter()
            pixels = furnace.render(scene, "EEVEE", 4)
            second = min(second, time.perf_counter() - start)
        means = addon_module("scenes.readout").sphere_means(pixels, grid)
        errors = np.abs(np.stack([means[b] / reference[b] - 1 for b in means]))
        group = next((n.node_tree for o in scene.objects for s in o.material_slots if s.material
                      for n in s.material.node_tree.nodes if n.bl_idname == "ShaderNodeGroup"), None)
        variants.append({"name": name, "max": errors.max(), "mean": errors.mean(), "render": second,
                         "compile": first - second, "nodes": len(group.nodes) if group else 1})
        furnace.remove_scene(scene)
    engines = []
    ref_samples = 256 if quick else 1024
    best = measure.measure(presets, ["MULTI_GGX"], roughness, cycles_samples=ref_samples, engines=("CYCLES",))
    for engine, counts in (("EEVEE", [1, 4, 16] if quick else [1, 4, 16, 64]),
                           ("CYCLES", [16, 64] if quick else [16, 64, 256, 1024])):
        for samples in counts:
            result = measure.measure(presets, ["MULTI_GGX"], roughness, eevee_samples=samples,
                                     cycles_samples=samples, engines=(engine,))
            errors = np.abs(np.stack([result.means[engine][b] / best.means["CYCLES"][b] - 1
                                      for b in result.means[engine]]))
            engines.append({"engine": engine, "samples": samples, "seconds": result.seconds[engine],
                            "error": errors.max()})
    return {"version": bpy.app.version_string, "variants": variants, "engines": engines,
            "reference_samples": ref_samples}


def conversion_study(quick):
    """Convert and restore on a file of many materials (a quarter each: a textured Principled,
    a Mix/Add chain, a shared library group, that group nested in another taking a shader),
    then the property-based graph test drawn thousands of times."""
    import bpy
    import pytest
    examples = 500 if quick else 5000
    os.environ["GRAPH_EXAMPLES"] = str(examples)  # read when test_graphs is first imported
    sys.path.insert(0, os.path.join(ROOT, "tests", "blender"))
    from test_convert import layered_material, snapshot, textured_material
    from test_groups import group_material, studio_layer
    convert = addon_module("nodes.convert")
    bpy.ops.wm.read_homefile(use_empty=True)
    count = 100 if quick else 500
    makers = (lambda i: textured_material(f"Textured {i}"), lambda i: layered_material(f"Layered {i}", 0.5),
              lambda i: group_material(f"Library {i}", 0.5),
              lambda i: group_material(f"Nested {i}", 0.5, studio_layer(), {"Base Color": (0.5, 0.5, 0.5, 1.0)}))
    materials = [makers[i % 4](i) for i in range(count)]
    before = {m.name: snapshot(m.node_tree) for m in materials}
    nodes = sum(len(m.node_tree.nodes) for m in materials)
    start = time.perf_counter()
    report = convert.convert(materials)
    convert_s = time.perf_counter() - start
    start = time.perf_counter()
    convert.restore(materials)
    restore_s = time.perf_counter() - start
    identical = all(snapshot(m.node_tree) == before[m.name] for m in materials)
    start = time.perf_counter()
    status = pytest.main(["-q", "-p", "no:cacheprovider", os.path.join(ROOT, "tests", "blender", "test_graphs.py")])
    return {"materials": count, "nodes": nodes, "converted": len(report.converted), "convert": convert_s,
            "restore": restore_s, "identical": identical, "examples": examples,
            "graphs": time.perf_counter() - start, "graphs_passed": status == 0}


def lighting_study(quick):
    """Match Cycles Lighting under Blender's HDRIs and a Sky Texture: accuracy and what the
    matched settings cost in EEVEE render time (tools/lighting_parity.py)."""
    import lighting_parity
    worlds = ["city", "courtyard"] if quick else ["city", "forest", "courtyard", *SKY_SUN_ROTATION]
    return [lighting_parity.study(name, 64 if quick else 128, 16) for name in worlds]


def variant_study(quick):
    """Each group variant's EEVEE render and first-render time against the built-in."""
    if quick:
        return variant_cost.study(("metal", "dielectric"), ("furnace",), cell=64)
    return (variant_cost.study(worlds=("furnace",), cell=128)
            + variant_cost.study(("metal", "dielectric"), ("city",), cell=128))


def main():
    parser = argparse.ArgumentParser(prog="./dev bench")
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--out", default=os.path.join(ROOT, "docs"))
    parser.add_argument("--graphs", action="store_true", help="only the graph-scale study (docs/graph-scale.md)")
    args = parser.parse_args()
    os.makedirs(os.path.join(args.out, "images"), exist_ok=True)
    start = time.perf_counter()
    graphs.write(os.path.join(args.out, "graph-scale.md"), graphs.study(args.quick), args.quick)
    print(f"wrote {args.out}/graph-scale.md in {time.perf_counter() - start:.0f} s")
    if args.graphs:
        return
    bake_rows, ref = bake_study(args.quick)
    print(f"bake study: {len(bake_rows)} bakes, {time.perf_counter() - start:.0f} s")
    import tempfile
    storage = storage_study(tempfile.mkdtemp())
    full = full_table_study(args.quick)
    blender_rows = blender_study(args.quick)
    blender_rows["lighting"] = lighting_study(args.quick)
    blender_rows["conversion"] = conversion_study(args.quick)
    blender_rows["variant_cost"] = variant_study(args.quick)
    pareto_plot(os.path.join(args.out, "images", "bench_pareto.png"), bake_rows)
    write_report(os.path.join(args.out, "accuracy-vs-time.md"), bake_rows, ref, storage, blender_rows,
                 args.quick, full)
    print(f"wrote {args.out}/accuracy-vs-time.md in {time.perf_counter() - start:.0f} s")


if __name__ == "__main__":
    main()
