#!/usr/bin/python3
"""Tiles a configuration k times along each axis: k^3 copies in a box k times wider.

    /usr/bin/python3 bench/tile_configuration.py IN.xyz OUT.xyz [--copies 2]

The configuration must be at a whole strain, where the Lees-Edwards offset is a whole number of
boxes, so that the copies fit together across the sheared boundary too: the tiled suspension is
the same sheared state at k^3 times the particle count (the scaling study's N = 4000 is the
stored N = 500 state tiled twice). Springs are not in a configuration file: they start relaxed.
"""
import argparse
import sys


def tile(source, target, copies=2):
    with open(source) as f:
        n = int(f.readline())
        header = f.readline().rstrip("\n")
        rows = [f.readline().split() for _ in range(n)]
    lattice = header.split('Lattice="')[1].split('"')[0]
    edge = float(lattice.split()[0])
    strain = float(header.split("strain=")[1].split()[0])
    if abs(strain - round(strain)) > 1e-12:
        sys.exit(f"tile_configuration: {source} is at strain {strain}, not a whole one")
    big = copies * edge
    out = [str(n * copies ** 3),
           header.replace(f'Lattice="{lattice}"', f'Lattice="{big!r} 0 0 0 {big!r} 0 0 0 {big!r}"')]
    for i in range(copies):
        for j in range(copies):
            for k in range(copies):
                for r in rows:
                    x, y, z = (float(r[1]) + i * edge, float(r[2]) + j * edge,
                               float(r[3]) + k * edge)
                    out.append(f"{r[0]} {x!r} {y!r} {z!r} {' '.join(r[4:])}")
    with open(target, "w") as f:
        f.write("\n".join(out) + "\n")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("source")
    p.add_argument("target")
    p.add_argument("--copies", type=int, default=2)
    a = p.parse_args()
    tile(a.source, a.target, a.copies)


if __name__ == "__main__":
    main()
