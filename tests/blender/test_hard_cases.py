"""Extreme inputs under a grey furnace (world 0.5), silhouettes and back faces: every pixel
finite and non-negative, and no in-range material reflecting more than it receives (2%
tolerance), in both engines. Linked inputs reach the node unclamped (NaN included)."""

import importlib

import numpy as np
import pytest

from conftest import ADDON

ROUGHNESS = [0.0, 1e-6, 1e-3, 1.0, 1.5, -0.5]
CASES = [  # label, Principled inputs, in range (when roughness is in [0, 1])
    ("white metal", {"Base Color": (1, 1, 1, 1), "Metallic": 1.0}, True),
    ("half metal", {"Base Color": (1, 1, 1, 1), "Metallic": 0.5}, True),
    ("black, IOR 1", {"Base Color": (0, 0, 0, 1), "IOR": 1.0}, True),
    ("white, IOR 1.0001", {"Base Color": (1, 1, 1, 1), "IOR": 1.0001}, True),
    ("white, IOR 100", {"Base Color": (1, 1, 1, 1), "IOR": 100.0}, True),
    ("white, coat IOR 1", {"Base Color": (1, 1, 1, 1), "Coat Weight": 1.0, "Coat IOR": 1.0,
                           "Coat Roughness": 0.0}, True),
    ("white, coat IOR 100", {"Base Color": (1, 1, 1, 1), "Coat Weight": 1.0, "Coat IOR": 100.0}, True),
    ("white metal, black edge tint", {"Base Color": (1, 1, 1, 1), "Metallic": 1.0,
                                      "Specular Tint": (0, 0, 0, 1)}, True),
    ("white, sheen 1", {"Base Color": (1, 1, 1, 1), "Sheen Weight": 1.0, "Sheen Roughness": 1.0}, True),
    ("white, subsurface 1", {"Base Color": (1, 1, 1, 1), "Subsurface Weight": 1.0}, True),
    ("white, subsurface radius 1e4, anisotropy 0.9", {"Base Color": (1, 1, 1, 1), "Subsurface Weight": 1.0,
                                                      "Subsurface Radius": (1e4, 1e4, 1e4), "Subsurface Scale": 1.0,
                                                      "Subsurface Anisotropy": 0.9}, True),
    ("glass, IOR 1", {"Base Color": (1, 1, 1, 1), "Transmission Weight": 1.0, "IOR": 1.0}, True),
    ("white, half glass, half metal", {"Base Color": (1, 1, 1, 1), "Transmission Weight": 0.5,
                                       "Metallic": 0.5}, True),
    ("white metal beside a glass", {"Base Color": (1, 1, 1, 1), "Transmission Weight": 1.0, "Metallic": 0.5}, True),
    ("black glass", {"Base Color": (0, 0, 0, 1), "Transmission Weight": 1.0}, True),
    ("glass, IOR 0.75", {"Base Color": (1, 1, 1, 1), "Transmission Weight": 1.0, "IOR": 0.75}, True),
    ("white metal, anisotropy 1", {"Base Color": (1, 1, 1, 1), "Metallic": 1.0, "Anisotropic": 1.0,
                                   "Anisotropic Rotation": 0.3}, True),
    ("white, thin film 1e5 nm", {"Base Color": (1, 1, 1, 1), "Thin Film Thickness": 1e5}, True),
    ("white, thin film IOR 1", {"Base Color": (1, 1, 1, 1), "Thin Film Thickness": 500.0,
                                "Thin Film IOR": 1.0}, True),
    ("white metal, thin film", {"Base Color": (1, 1, 1, 1), "Metallic": 1.0, "Thin Film Thickness": 500.0}, True),
    ("black metal, thin film IOR 3", {"Base Color": (0, 0, 0, 1), "Metallic": 1.0, "Thin Film Thickness": 500.0,
                                      "Thin Film IOR": 3.0}, True),
    ("over-range colour", {"Base Color": (4, 2, 1, 1), "Metallic": 0.5}, False),
    ("metal, edge tint 3", {"Base Color": (0.5, 0.5, 0.5, 1), "Metallic": 1.0,
                            "Specular Tint": (3, 3, 3, 1)}, False),
    ("IOR 0.5", {"Base Color": (1, 1, 1, 1), "IOR": 0.5}, False),
    ("glass, IOR 100, tint 3", {"Base Color": (1, 1, 1, 1), "Transmission Weight": 1.0, "IOR": 100.0,
                                "Specular Tint": (3, 3, 3, 1)}, False),
    ("negative inputs", {"Base Color": (-1, 0.5, 2, 1), "Metallic": -1.0, "IOR": -2.0,
                         "Coat Weight": 1.5, "Specular IOR Level": -1.0}, False),
]
NAN = float("nan")
LINKED = [  # label, Principled inputs, inputs fed by a Value or RGB node (so unclamped)
    ("coat -0.5, linked", {"Base Color": (1, 1, 1, 1)}, {"Coat Weight": -0.5}),
    ("coat 1.5, linked", {"Base Color": (1, 1, 1, 1)}, {"Coat Weight": 1.5}),
    ("metallic NaN, linked", {"Base Color": (1, 1, 1, 1)}, {"Metallic": NAN}),
    ("roughness NaN, linked", {"Base Color": (1, 1, 1, 1)}, {"Roughness": NAN}),
    ("edge tint NaN, linked", {"Base Color": (1, 1, 1, 1), "Metallic": 1.0},
     {"Specular Tint": (NAN, 0.5, 0.5, 1.0)}),
    *[(f"{name.lower()} {value}, linked", {"Base Color": (1, 1, 1, 1)}, {name: value})
      for name in ("Sheen Weight", "Subsurface Weight", "Transmission Weight") for value in (-0.5, 1.5, NAN)],
    *[(f"anisotropy {value}, rotation 0.7, linked", {"Base Color": (1, 1, 1, 1), "Metallic": 1.0},
       {"Anisotropic": value, "Anisotropic Rotation": 0.7}) for value in (-1.0, 1.0)],
    ("thin film NaN, linked", {"Base Color": (1, 1, 1, 1)}, {"Thin Film Thickness": NAN}),
    *[(f"subsurface scale {value}, linked", {"Base Color": (1, 1, 1, 1), "Subsurface Weight": 1.0},
       {"Subsurface Scale": value}) for value in (-1.0, 1e30, NAN)],
    *[(f"thin film IOR {value}, linked", {"Base Color": (1, 1, 1, 1), "Thin Film Thickness": 500.0},
       {"Thin Film IOR": value}) for value in (0.5, NAN)],
]


def linked_material(label, inputs, linked, roughness):
    furnace = importlib.import_module(ADDON + ".scenes.furnace")
    convert = importlib.import_module(ADDON + ".nodes.convert")
    material = furnace.principled_material(f"hard {label} {roughness}", inputs, roughness, "MULTI_GGX")
    tree = material.node_tree
    principled = next(n for n in tree.nodes if n.bl_idname == "ShaderNodeBsdfPrincipled")
    for name, value in linked.items():
        source = tree.nodes.new("ShaderNodeRGB" if isinstance(value, tuple) else "ShaderNodeValue")
        source.outputs[0].default_value = value
        tree.links.new(source.outputs[0], principled.inputs[name])
    assert convert.convert([material]).converted
    return material


@pytest.fixture(scope="module")
def renders(addon):
    import bpy
    bpy.ops.wm.read_homefile(use_empty=True)
    furnace = importlib.import_module(ADDON + ".scenes.furnace")
    readout = importlib.import_module(ADDON + ".scenes.readout")
    rows = [(label, (lambda inputs: lambda r: furnace.principled_material(
        f"hard {label} {r}", inputs, r, "NODE"))(inputs)) for label, inputs, _ in CASES]
    rows += [(label, (lambda label, inputs, linked: lambda r: linked_material(label, inputs, linked, r))(
        label, inputs, linked)) for label, inputs, linked in LINKED]
    scene, grid = furnace.build_scene("Hard cases", rows, ROUGHNESS, cell_px=32, world=0.5)
    # behind the spheres, a wall turned away from the camera: everything between them is a
    # back face (N.V < 0 before Blender flips the shading normal)
    wall = bpy.data.meshes.new("Back wall")
    wall.from_pydata([(-50, 5, -50), (-50, 5, 50), (50, 5, 50), (50, 5, -50)], [], [(0, 1, 2, 3)])
    assert wall.polygons[0].normal.y > 0  # facing away from the camera at y = -20
    wall.materials.append(furnace.principled_material("hard wall", {"Metallic": 1.0}, 0.5, "NODE"))
    scene.collection.objects.link(bpy.data.objects.new("Back wall", wall))
    out = {}
    for engine, samples in (("EEVEE", 1), ("CYCLES", 64)):
        pixels = furnace.render(scene, engine, samples)
        out[engine] = (pixels, readout.sphere_means(pixels, grid))
    furnace.remove_scene(scene)
    return out


@pytest.mark.endpoints
@pytest.mark.parametrize("engine", ["EEVEE", "CYCLES"])
def test_every_pixel_is_finite_and_non_negative(renders, engine):
    pixels, _ = renders[engine]
    assert np.all(np.isfinite(pixels)) and pixels.min() >= 0.0
    print(f"{engine}: min pixel {pixels.min():.4f}, max pixel {pixels[..., :3].max():.4f}")
    assert abs(pixels[0, 0, 0] - 0.5) > 0.01  # the corner shows the back wall, not the world


@pytest.mark.endpoints
@pytest.mark.parametrize("engine", ["EEVEE", "CYCLES"])
def test_in_range_materials_reflect_no_more_than_they_receive(renders, engine):
    _, means = renders[engine]
    in_range = [i for i, (_, _, ok) in enumerate(CASES) if ok]
    columns = [c for c, r in enumerate(ROUGHNESS) if 0.0 <= r <= 1.0]
    for band in means.values():
        values = band[np.ix_(in_range, columns)]
        worst = values.max()
        label = CASES[in_range[np.unravel_index(values.argmax(), values.shape)[0]]][0]
        print(f"{engine}: brightest in-range band mean {worst:.4f} (world 0.5), {label}")
        assert worst <= 0.5 * 1.02, (worst, label)
