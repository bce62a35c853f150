"""Reference values copied from Cycles' own precomputed GGX albedo tables.

Source: Blender, ``intern/cycles/scene/shader.tables`` (Apache-2.0), arrays ``table_ggx_E[1024]``
(32 x 32) and ``table_ggx_Eavg[32]``, as read in ``microfacet_ggx_preserve_energy``
(``intern/cycles/kernel/closure/bsdf_microfacet.h``):
``lookup_table_read_2D(kg, rough, mu, ggx_E, 32, 32)`` with ``rough = sqrt(sqrt(alpha_x alpha_y))``,
which is the Principled roughness, and ``mu = N.V``; grid node ``i`` of either axis sits at
``i / 31``. Row ``j`` of ``table_ggx_E`` is ``mu = j / 31``, column ``i`` roughness ``i / 31``.
Cycles bakes these with its own sampler (``cycles_precompute.cpp``): they share no code with ours.
"""

# (row j: mu = j / 31, column i: roughness = i / 31) -> table_ggx_E[j * 32 + i]
GGX_E = {
    (5, 8): 0.923989, (5, 15): 0.861611, (5, 23): 0.800592, (5, 31): 0.681600,
    (10, 8): 0.971656, (10, 15): 0.846089, (10, 23): 0.717566, (10, 31): 0.544843,
    (19, 8): 0.990430, (19, 15): 0.886116, (19, 23): 0.653169, (19, 31): 0.406965,
    (31, 8): 0.995072, (31, 15): 0.926694, (31, 23): 0.638454, (31, 31): 0.306853,
}

# column i: roughness = i / 31 -> table_ggx_Eavg[i]
GGX_EAVG = {0: 1.000000, 8: 0.985805, 15: 0.893209, 23: 0.664547, 31: 0.409137}
