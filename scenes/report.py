"""Furnace readouts as rows, CSV and JSON (one implementation for the operator and ./dev demo)."""

import csv
import io
import json

import numpy as np

from .files import atomic_write

FIELDS = ("material", "mode", "engine", "band", "roughness", "R", "G", "B",
          "expected_R", "expected_G", "expected_B", "error_R", "error_G", "error_B", "flagged")
TOLERANCE = 0.03  # spheres further than this from their expected value are flagged


def readout_rows(result, expected_for, tolerance=TOLERANCE):
    """One row per (material, mode, engine, band, roughness). ``expected_for(preset, band)``
    gives the expected (roughness, 3) values, or None where there is nothing to expect."""
    rows = []
    for preset, mode in result.rows:
        if mode == "DIFFUSE":
            continue
        for band in ("centre", "ring"):
            target = expected_for(preset, band)
            for engine, means in result.means.items():
                values = means[band][result.row(preset, mode)]
                for c, roughness in enumerate(result.roughness):
                    row = {"material": preset, "mode": mode, "engine": engine, "band": band,
                           "roughness": round(float(roughness), 4)}
                    row.update(zip("RGB", (round(float(v), 5) for v in values[c])))
                    if target is None:
                        row.update({f"{k}_{ch}": None for k in ("expected", "error") for ch in "RGB"})
                        row["flagged"] = False
                    else:
                        error = values[c] / np.maximum(target[c], 1e-6) - 1.0
                        row.update({f"expected_{ch}": round(float(t), 5) for ch, t in zip("RGB", target[c])})
                        row.update({f"error_{ch}": round(float(e), 5) for ch, e in zip("RGB", error)})
                        row["flagged"] = bool(np.abs(error).max() > tolerance)
                    rows.append(row)
    return rows


def write_csv(path, rows):
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=FIELDS)
    writer.writeheader()
    writer.writerows(rows)
    atomic_write(path, buffer.getvalue())


def write_json(path, data, meta, key="spheres"):
    atomic_write(path, json.dumps({"meta": meta, key: data}, indent=1))


def row_error(row):
    """A readout row's largest |error| over its channels."""
    return max(abs(row[f"error_{ch}"]) for ch in "RGB")


def worst_errors(rows, engine="EEVEE"):
    """{(material, mode): max |error| over roughness, bands and channels} for ``engine``."""
    worst = {}
    for row in rows:
        if row["engine"] == engine and row["error_R"] is not None:
            key = (row["material"], row["mode"])
            worst[key] = max(worst.get(key, 0.0), row_error(row))
    return worst
