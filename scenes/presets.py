"""Published material presets, from outside the project: the example library of MaterialX
(github.com/AcademySoftwareFoundation/MaterialX, resources/Materials/Examples), whose materials
are written for four shading models by their authors: OpenPBR (Academy Software Foundation),
Autodesk Standard Surface, glTF PBR (Khronos, with its KHR material extensions) and Disney's
principled BRDF. Each is kept as authored (its file and values) and mapped onto the Principled
BSDF once, by ``principled`` below; values a file leaves out take its model's defaults.

What the mapping leaves out, each because the Principled BSDF has no such input: volumes
(transmission depth, colour and scatter: honey, ketchup), thin walls (OpenPBR's soap bubble,
left out), emission in nits (OpenPBR's light bulb, left out), the coat's darkening and its
effect on roughness, Disney's specular tint and sheen tint."""

from . import furnace

EXAMPLES = "AcademySoftwareFoundation/MaterialX: resources/Materials/Examples/"

# name: (model, file under EXAMPLES, values as the file gives them)
PRESETS = {
    "OpenPBR aluminium, brushed": ("open_pbr", "OpenPbr/open_pbr_aluminum_brushed.mtlx", {
        "base_color": (0.912, 0.914, 0.920), "base_metalness": 1.0, "specular_color": (0.970, 0.979, 0.988),
        "specular_roughness": 0.2, "specular_anisotropy": 0.9, "specular_rotation": 0.25}),
    "OpenPBR car paint": ("open_pbr", "OpenPbr/open_pbr_carpaint.mtlx", {
        "base_color": (0.1, 0.6, 0.9), "specular_ior": 1.6, "specular_roughness": 0.3, "coat_weight": 1.0,
        "coat_roughness": 0.02, "coat_ior": 1.6}),
    "OpenPBR default": ("open_pbr", "OpenPbr/open_pbr_default.mtlx", {}),
    "OpenPBR glass": ("open_pbr", "OpenPbr/open_pbr_glass.mtlx", {
        "specular_roughness": 0.0, "specular_ior": 1.52, "transmission_weight": 1.0}),
    "OpenPBR honey": ("open_pbr", "OpenPbr/open_pbr_honey.mtlx", {
        "specular_roughness": 0.0, "specular_ior": 1.504, "transmission_weight": 1.0,
        "transmission_color": (0.83, 0.4, 0.04)}),
    "OpenPBR ketchup": ("open_pbr", "OpenPbr/open_pbr_ketchup.mtlx", {
        "base_color": (0.164, 0.006, 0.002), "specular_roughness": 0.0, "specular_ior": 1.3,
        "subsurface_weight": 1.0, "subsurface_color": (0.164, 0.006, 0.002),
        "subsurface_radius_scale": (0.476, 0.058, 0.039)}),
    "OpenPBR pearl": ("open_pbr", "OpenPbr/open_pbr_pearl.mtlx", {
        "base_color": (0.8, 0.75, 0.7), "specular_roughness": 0.35, "specular_ior": 1.5, "subsurface_weight": 1.0,
        "subsurface_color": (0.8, 0.75, 0.7), "subsurface_radius_scale": (0.3, 0.5, 0.3), "coat_weight": 1.0,
        "coat_roughness": 0.15, "coat_ior": 1.68, "thin_film_thickness": 420.0, "thin_film_ior": 2.0}),
    "OpenPBR velvet": ("open_pbr", "OpenPbr/open_pbr_velvet.mtlx", {
        "base_color": (0.02, 0.02, 0.02), "specular_roughness": 0.8, "fuzz_weight": 1.0,
        "fuzz_color": (0.4, 0.4, 0.4), "fuzz_roughness": 0.5}),
    "Standard Surface car paint": ("standard_surface", "StandardSurface/standard_surface_carpaint.mtlx", {
        "base": 0.5, "base_color": (0.1037792, 0.59212029, 0.85064936), "specular": 1.0,
        "specular_roughness": 0.4, "specular_anisotropy": 0.5, "coat": 1.0, "coat_roughness": 0.0}),
    "Standard Surface chrome": ("standard_surface", "StandardSurface/standard_surface_chrome.mtlx", {
        "base": 1.0, "base_color": (1.0, 1.0, 1.0), "specular": 1.0, "specular_roughness": 0.0, "metalness": 1.0}),
    "Standard Surface copper": ("standard_surface", "StandardSurface/standard_surface_copper.mtlx", {
        "base": 1.0, "specular": 0.0, "specular_roughness": 0.25, "metalness": 1.0, "coat": 1.0,
        "coat_color": (0.96467984, 0.37626296, 0.25818297), "coat_roughness": 0.2}),
    "Standard Surface default": ("standard_surface", "StandardSurface/standard_surface_default.mtlx", {
        "base": 0.8, "base_color": (1.0, 1.0, 1.0), "specular_roughness": 0.1, "specular_IOR": 1.52,
        "coat_roughness": 0.1}),
    "Standard Surface glass": ("standard_surface", "StandardSurface/standard_surface_glass.mtlx", {
        "base": 0.0, "specular": 1.0, "specular_roughness": 0.01, "specular_IOR": 1.52, "transmission": 1.0,
        "transmission_color": (1.0, 1.0, 1.0)}),
    "Standard Surface gold": ("standard_surface", "StandardSurface/standard_surface_gold.mtlx", {
        "base": 1.0, "base_color": (0.944, 0.776, 0.373), "specular": 1.0, "specular_color": (0.998, 0.981, 0.751),
        "specular_roughness": 0.02, "metalness": 1.0}),
    "Standard Surface grey sphere": ("standard_surface", "StandardSurface/standard_surface_greysphere.mtlx", {
        "base": 1.0, "base_color": (0.18, 0.18, 0.18), "specular": 1.0, "specular_roughness": 0.7,
        "specular_IOR": 1.5}),
    "Standard Surface jade": ("standard_surface", "StandardSurface/standard_surface_jade.mtlx", {
        "base": 0.5, "base_color": (0.0603, 0.4398, 0.1916), "specular_roughness": 0.25, "specular_IOR": 2.418,
        "subsurface": 0.4, "subsurface_color": (0.0603, 0.4398, 0.1916), "subsurface_scale": 0.1}),
    "Standard Surface brushed metal": ("standard_surface", "StandardSurface/standard_surface_metal_brushed.mtlx", {
        "base": 1.0, "base_color": (0.5, 0.5, 0.5), "specular": 0.0, "specular_roughness": 0.25,
        "specular_IOR": 1.52, "specular_anisotropy": 0.65, "specular_rotation": 0.5, "metalness": 1.0}),
    "Standard Surface plastic": ("standard_surface", "StandardSurface/standard_surface_plastic.mtlx", {
        "base": 1.0, "base_color": (0.10470402, 0.24188282, 0.81800002), "specular_roughness": 0.3246753}),
    "Standard Surface sheen": ("standard_surface", "StandardSurface/standard_surface_sheen.mtlx", {
        "base": 0.172, "base_color": (0.3, 0.16, 1.0), "specular": 0.0, "sheen": 1.0,
        "sheen_color": (0.5, 0.16, 0.8), "sheen_roughness": 0.047}),
    "Standard Surface thin film": ("standard_surface", "StandardSurface/standard_surface_thin_film.mtlx", {
        "base": 0.0, "base_color": (1.0, 1.0, 1.0), "specular": 1.0, "specular_roughness": 0.02,
        "specular_IOR": 2.5, "thin_film_thickness": 550.0, "thin_film_IOR": 1.5}),
    "Standard Surface velvet": ("standard_surface", "StandardSurface/standard_surface_velvet.mtlx", {
        "base_color": (0.029130585, 0.0, 0.047337279), "specular": 0.0, "specular_color": (0.0, 0.0, 0.0),
        "specular_roughness": 0.69277108, "specular_IOR": 0.0, "sheen": 1.0, "sheen_color": (0.40380001, 0.057999998, 1.0)}),
    "glTF default": ("gltf_pbr", "GltfPbr/gltf_pbr_default.mtlx", {
        "base_color": (0.8, 0.8, 0.8), "metallic": 0.0, "roughness": 0.0}),
    "glTF glass": ("gltf_pbr", "GltfPbr/gltf_pbr_glass.mtlx", {
        "metallic": 0.0, "roughness": 0.01, "transmission": 1.0, "ior": 1.52}),
    "glTF iridescence": ("gltf_pbr", "GltfPbr/gltf_pbr_iridescence.mtlx", {
        "base_color": (0.0, 0.0, 0.0), "metallic": 0.0, "roughness": 0.02, "ior": 2.5, "iridescence": 1.0,
        "iridescence_ior": 1.5, "iridescence_thickness": 550.0}),
    "Disney car paint": ("disney_principled", "DisneyPrincipled/disney_principled_carpaint.mtlx", {
        "baseColor": (0.0518895, 0.29606, 0.425324), "roughness": 0.4, "anisotropic": 0.5, "clearcoat": 1.0}),
    "Disney glass": ("disney_principled", "DisneyPrincipled/disney_principled_glass.mtlx", {
        "baseColor": (1.0, 1.0, 1.0), "roughness": 0.01, "specTrans": 1.0, "ior": 1.52}),
    "Disney gold": ("disney_principled", "DisneyPrincipled/disney_principled_gold.mtlx", {
        "baseColor": (0.944, 0.776, 0.373), "metallic": 1.0, "roughness": 0.02}),
    "Disney plastic": ("disney_principled", "DisneyPrincipled/disney_principled_plastic.mtlx", {
        "baseColor": (0.104704, 0.241883, 0.818), "roughness": 0.324675}),
}

# each model's defaults, as its MaterialX definition gives them (those the mapping reads)
DEFAULTS = {
    "open_pbr": {"base_weight": 1.0, "base_color": (0.8, 0.8, 0.8), "base_metalness": 0.0,
                 "base_diffuse_roughness": 0.0, "specular_weight": 1.0, "specular_color": (1.0, 1.0, 1.0),
                 "specular_roughness": 0.3, "specular_ior": 1.5, "specular_anisotropy": 0.0,
                 "specular_rotation": 0.0, "transmission_weight": 0.0, "transmission_color": (1.0, 1.0, 1.0),
                 "subsurface_weight": 0.0, "subsurface_color": (0.8, 0.8, 0.8), "subsurface_radius": 1.0,
                 "subsurface_radius_scale": (1.0, 0.5, 0.25), "fuzz_weight": 0.0, "fuzz_color": (1.0, 1.0, 1.0),
                 "fuzz_roughness": 0.5, "coat_weight": 0.0, "coat_color": (1.0, 1.0, 1.0), "coat_roughness": 0.0,
                 "coat_ior": 1.6, "thin_film_thickness": 0.0, "thin_film_ior": 1.5},
    "standard_surface": {"base": 1.0, "base_color": (0.8, 0.8, 0.8), "diffuse_roughness": 0.0, "metalness": 0.0,
                         "specular": 1.0, "specular_color": (1.0, 1.0, 1.0), "specular_roughness": 0.2,
                         "specular_IOR": 1.5, "specular_anisotropy": 0.0, "specular_rotation": 0.0,
                         "transmission": 0.0, "transmission_color": (1.0, 1.0, 1.0), "subsurface": 0.0,
                         "subsurface_color": (1.0, 1.0, 1.0), "subsurface_radius": (1.0, 1.0, 1.0),
                         "subsurface_scale": 1.0, "sheen": 0.0, "sheen_color": (1.0, 1.0, 1.0),
                         "sheen_roughness": 0.3, "coat": 0.0, "coat_color": (1.0, 1.0, 1.0), "coat_roughness": 0.1,
                         "coat_IOR": 1.5, "thin_film_thickness": 0.0, "thin_film_IOR": 1.5},
    "gltf_pbr": {"base_color": (1.0, 1.0, 1.0), "metallic": 1.0, "roughness": 1.0, "ior": 1.5, "specular": 1.0,
                 "specular_color": (1.0, 1.0, 1.0), "transmission": 0.0, "sheen_color": (0.0, 0.0, 0.0),
                 "sheen_roughness": 0.0, "clearcoat": 0.0, "clearcoat_roughness": 0.0, "iridescence": 0.0,
                 "iridescence_ior": 1.3, "iridescence_thickness": 100.0},
    "disney_principled": {"baseColor": (0.16, 0.16, 0.16), "metallic": 0.0, "roughness": 0.5, "specular": 0.5,
                          "anisotropic": 0.0, "specTrans": 0.0, "ior": 1.5, "clearcoat": 0.0,
                          "clearcoatGloss": 1.0},
}


def principled(model, values):
    """The Principled BSDF inputs of a preset of ``model`` with ``values`` (its defaults filling
    the rest). One Base Color serves the Principled's diffuse, metal, subsurface and
    transmission, so a transmissive preset's is its transmission colour, a subsurface one's
    its subsurface colour (these presets give both colours alike or no base)."""
    v = dict(DEFAULTS[model], **values)
    rgba = lambda c: (*c, 1.0)  # noqa: E731
    if model == "open_pbr":
        base = tuple(v["base_weight"] * c for c in v["base_color"])
        if v["transmission_weight"] > 0.0:
            base = v["transmission_color"]
        elif v["subsurface_weight"] > 0.0:
            base = v["subsurface_color"]
        inputs = {"Base Color": rgba(base), "Metallic": v["base_metalness"], "Roughness": v["specular_roughness"],
                  "IOR": v["specular_ior"], "Specular IOR Level": 0.5 * v["specular_weight"],
                  "Specular Tint": rgba(v["specular_color"]), "Anisotropic": v["specular_anisotropy"],
                  "Anisotropic Rotation": v["specular_rotation"], "Transmission Weight": v["transmission_weight"],
                  "Subsurface Weight": v["subsurface_weight"],
                  "Subsurface Radius": tuple(v["subsurface_radius"] * s for s in v["subsurface_radius_scale"]),
                  "Subsurface Scale": 1.0, "Sheen Weight": v["fuzz_weight"], "Sheen Tint": rgba(v["fuzz_color"]),
                  "Sheen Roughness": v["fuzz_roughness"], "Coat Weight": v["coat_weight"],
                  "Coat Tint": rgba(v["coat_color"]), "Coat Roughness": v["coat_roughness"], "Coat IOR": v["coat_ior"],
                  # the examples give the film in nm (OpenPBR 1.0 takes micrometres)
                  "Thin Film Thickness": v["thin_film_thickness"], "Thin Film IOR": v["thin_film_ior"],
                  "Diffuse Roughness": v["base_diffuse_roughness"]}
    elif model == "standard_surface":
        base = tuple(v["base"] * c for c in v["base_color"])
        if v["transmission"] > 0.0:
            base = v["transmission_color"]
        inputs = {"Base Color": rgba(base), "Metallic": v["metalness"], "Roughness": v["specular_roughness"],
                  "IOR": v["specular_IOR"], "Specular IOR Level": 0.5 * v["specular"],
                  "Specular Tint": rgba(v["specular_color"]), "Anisotropic": v["specular_anisotropy"],
                  "Anisotropic Rotation": v["specular_rotation"], "Transmission Weight": v["transmission"],
                  "Subsurface Weight": v["subsurface"], "Subsurface Radius": v["subsurface_radius"],
                  "Subsurface Scale": v["subsurface_scale"], "Sheen Weight": v["sheen"],
                  "Sheen Tint": rgba(v["sheen_color"]), "Sheen Roughness": v["sheen_roughness"],
                  "Coat Weight": v["coat"], "Coat Tint": rgba(v["coat_color"]), "Coat Roughness": v["coat_roughness"],
                  "Coat IOR": v["coat_IOR"], "Thin Film Thickness": v["thin_film_thickness"],
                  "Thin Film IOR": v["thin_film_IOR"], "Diffuse Roughness": v["diffuse_roughness"]}
    elif model == "gltf_pbr":  # as Blender's glTF importer maps the KHR extensions
        sheen = any(c > 0.0 for c in v["sheen_color"])
        inputs = {"Base Color": rgba(v["base_color"]), "Metallic": v["metallic"], "Roughness": v["roughness"],
                  "IOR": v["ior"], "Specular IOR Level": 0.5 * v["specular"], "Specular Tint": rgba(v["specular_color"]),
                  "Transmission Weight": v["transmission"], "Sheen Weight": 1.0 if sheen else 0.0,
                  "Sheen Tint": rgba(v["sheen_color"]), "Sheen Roughness": v["sheen_roughness"],
                  "Coat Weight": v["clearcoat"], "Coat Roughness": v["clearcoat_roughness"],
                  "Thin Film Thickness": v["iridescence_thickness"] if v["iridescence"] > 0.0 else 0.0,
                  "Thin Film IOR": v["iridescence_ior"]}
    else:  # Disney's principled BRDF: specular 0.5 is F0 0.04, as Specular IOR Level 0.5; its coat
        # a quarter-strength GGX of alpha mix(0.1, 0.001, gloss)
        inputs = {"Base Color": rgba(v["baseColor"]), "Metallic": v["metallic"], "Roughness": v["roughness"],
                  "IOR": v["ior"], "Specular IOR Level": v["specular"], "Anisotropic": v["anisotropic"],
                  "Transmission Weight": v["specTrans"], "Coat Weight": 0.25 * v["clearcoat"],
                  "Coat Roughness": (0.1 + (0.001 - 0.1) * v["clearcoatGloss"]) ** 0.5, "Coat IOR": 1.5}
    return inputs


def available_inputs(inputs):
    """``inputs`` this Blender's Principled BSDF has (Diffuse Roughness is from 4.3 on)."""
    names = furnace.principled_input_names()
    return {name: value for name, value in inputs.items() if name in names}


# columns: each preset as authored and 0.3 rougher (clamped to 1), as the issue measured them
ROUGHER = (0.0, 0.3)


def material(name, inputs, rougher):
    roughness = min(inputs["Roughness"] + rougher, 1.0)
    return furnace.principled_material(f"{name} +{rougher:.1f}", dict(inputs, Roughness=roughness), roughness,
                                       "MULTI_GGX")


def transmissive():
    """The rows of ``build_scene`` whose preset transmits (a glass)."""
    return [row for row, (model, _, values) in enumerate(PRESETS.values())
            if principled(model, values).get("Transmission Weight", 0.0) > 0.0]


def build_scene(world=1.0, cell_px=64, lambert=True):
    """A furnace scene of every preset (rows) as authored and rougher (columns), under ``world``
    (a uniform value or a World), with ``lambert`` a last row of white Lambertian spheres:
    (scene, Grid)."""
    rows = []
    for name, (model, _, values) in PRESETS.items():
        inputs = available_inputs(principled(model, values))
        rows.append((name, (lambda n, i: lambda rougher: material(n, i, rougher))(name, inputs)))
    if lambert:
        rows.append(furnace.LAMBERT_ROW)
    return furnace.build_scene("Published presets", rows, ROUGHER, cell_px=cell_px, world=world)
