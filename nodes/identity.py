"""What the add-on writes into a .blend to know its own: every custom-property key it sets on
node groups, nodes, images, materials, worlds and scenes, and the one test of "is this group
ours". Keys are part of the file format: files converted by earlier builds carry them, so a
key is never renamed."""

# on a Compensated PBR node group
VERSION = "cpbr_version"  # the group builder's version (group.GROUP_VERSION)
VARIANT = "cpbr_variant"  # the compensation variant (KULLA_CONTY, ARTICLE)
LOBES = "cpbr_lobes"  # the lobes the group holds (lobes.describe)
TABLE_FORMAT = "cpbr_table_format"  # the LUT format it reads (luts.FORMAT_VERSION)
FINGERPRINT = "cpbr_fingerprint"  # digest of its contents: differs once someone edits it
INTERFACE = "cpbr_interface"  # digest of the interface it was given (group._interface)

# on a converted node tree and its nodes: EEVEE's path beside the artist's nodes (engine_paths.py)
EEVEE_PATH = "cpbr_eevee_path"  # what convert added to the tree, so that restore takes exactly that away
EEVEE_TWINS = "cpbr_eevee_twins"  # a user group's interface sockets for EEVEE's path
TWIN_OF = "cpbr_twin_of"  # on a Compensated PBR node: the Principled BSDF it mirrors (marks reference)
MIRRORED = "cpbr_mirrored"  # on it: the Principled's distribution the mirror last took (twins.py)
MARK = "cpbr_mark"  # a node a record refers to (marks.py)
PARKED = "cpbr_parked"  # animation curves parked while their socket is gone

# written by 0.1.0, which replaced each Principled BSDF by the group (legacy.py reads them)
RESTORE = "cpbr_restore"  # on a group node: the Principled BSDF it replaced
ENGINE_PATHS = "cpbr_engine_paths"  # on a tree: the Material Outputs split into EEVEE and Cycles paths
CYCLES_TWINS = "cpbr_cycles_twins"  # on a user group: its interface sockets for the Cycles path
COPY_OF = "cpbr_copy_of"  # on a user group's copy: the group it was copied from

# on the LUT image
LUT_FORMAT = "cpbr_lut"  # the table format version the image holds
LUT_CUSTOM = "cpbr_custom"  # the image holds a table the user loaded, not the shipped one
LUT_SHA256 = "cpbr_sha256"  # digest of the packed file
LUT_PIXELS_SHA256 = "cpbr_pixels_sha256"  # digest of its decoded pixels
LUT_KEPT = "cpbr_kept"  # an older table format, kept for the groups that read its layout as they are

# on what the measuring scenes make, and on the scenes they measure
FURNACE = "cpbr_furnace"  # a furnace scene's material, world or scene: removed with it
OWNER = "cpbr_owner"  # a scene the furnace job made
WORLD = "cpbr_world"  # the furnace job's uniform world
READOUT = "cpbr_readout"  # the furnace readout the panel shows
LOOKDEV = "cpbr_lookdev"  # on a scene: its last lookdev comparison's summary, which the panel shows

# on a scene whose lighting Match Cycles Lighting set up
MATCHED_LIGHTING = "cpbr_matched_lighting"  # the world and the settings' values from before, for restore


def is_ours(tree):
    """Whether ``tree`` is a Compensated PBR node group, local or linked from a library."""
    return VERSION in tree


def is_local(tree):
    """Whether ``tree`` is a Compensated PBR node group of this file (one the add-on may
    rebuild, upgrade or repoint)."""
    return is_ours(tree) and tree.library is None
