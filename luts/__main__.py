"""Rebake the shipped table: ``python -m luts [--out PATH] [--samples N] [--resolution N]``."""

import argparse

from . import table


def main():
    parser = argparse.ArgumentParser(prog="python -m luts", description=__doc__)
    parser.add_argument("--out", default=table.SHIPPED_PATH)
    parser.add_argument("--samples", type=int, default=table.SAMPLES)
    parser.add_argument("--resolution", type=int, default=table.RESOLUTION)
    parser.add_argument("--z-slices", type=int, default=table.Z_SLICES)
    args = parser.parse_args()
    baked = table.bake(args.resolution, args.z_slices, args.samples)
    table.save(baked, args.out)
    print(f"baked {baked.width}x{baked.height} ({args.samples} samples per texel) "
          f"in {baked.bake_seconds:.2f} s -> {args.out}")


if __name__ == "__main__":
    main()
