#!/usr/bin/python3
"""LAMMPS (or LIGGGHTS) data file of atom_style sphere -> lbde particle CSV (dem.particles_csv).

    lammps_to_particles.py DATA --out particles.csv [--no-shift] [--length-unit F] [--density-unit F]

Reads the `Atoms` section (lines `id type diameter density x y z`, optionally followed by the three
image flags) and, when present, the `Velocities` section (`id vx vy vz wx wy wz`), and writes the
header `x,y,radius,density` (plus `vx,vy,omega` with velocities), one disk per atom, in the order
of the atom ids. radius = diameter / 2; omega = wz. The density column is the data file's, a mass per
volume (LAMMPS gives a sphere the mass 4/3 pi r^3 density, which lbde's dem.mass_convention =
"sphere" reproduces). Lengths are taken as metres and densities as kg/m^3 (LAMMPS `units si`);
--length-unit / --density-unit give the factors to SI otherwise (e.g. 1e-3 for mm, 1e3 for g/cm^3
with --length-unit 1e-2 for cgs). By default the coordinates are shifted so that the box corner
(xlo, ylo) becomes the origin of lbde's domain [0, lx] x [0, ly]; the box size is printed on stderr
(domain.lx, domain.ly). All atoms must lie in one plane (one z).

Dense packings carry initial overlaps: lbde refuses overlaps above 5 % of the smaller radius unless
the scene sets dem.max_initial_overlap. Errors: one line naming the file, the line and the reason,
exit status 2.
"""
import argparse
import os
import sys


class DataError(Exception):
    pass


SECTIONS = {"Atoms", "Velocities", "Masses", "Ellipsoids", "Lines", "Triangles", "Bodies", "Bonds", "Angles",
            "Dihedrals", "Impropers", "Pair Coeffs", "PairIJ Coeffs", "Bond Coeffs", "Angle Coeffs",
            "Dihedral Coeffs", "Improper Coeffs"}


def strip(line):
    return line.split("#", 1)[0].strip()


def read_data(path):
    """Returns (box, atoms, velocities): box = {xlo, xhi, ylo, yhi}, atoms[id] = (lineno, d, rho, x, y, z),
    velocities[id] = (vx, vy, wz)."""
    try:
        with open(path) as f:
            lines = f.read().splitlines()
    except OSError as e:
        raise DataError(f"{path}: cannot read: {e.strerror}")
    if not lines:
        raise DataError(f"{path}: empty file")
    box, counts = {}, {}
    atoms, velocities = {}, {}
    section, style = None, None
    for no, raw in enumerate(lines[1:], start=2):  # the first line is a title
        text = strip(raw)
        if not text:
            continue
        if text in SECTIONS:
            section = text
            if section == "Atoms" and "#" in raw:
                style = raw.split("#", 1)[1].strip()
                if style and style != "sphere":
                    raise DataError(f"{path}:{no}: Atoms section of atom_style '{style}': expected sphere "
                                    "(id type diameter density x y z)")
            continue
        words = text.split()
        if section is None:  # header: counts and box bounds
            try:
                if words[-2:] == ["xlo", "xhi"]:
                    box["xlo"], box["xhi"] = float(words[0]), float(words[1])
                elif words[-2:] == ["ylo", "yhi"]:
                    box["ylo"], box["yhi"] = float(words[0]), float(words[1])
                elif words[-3:] == ["xy", "xz", "yz"] and any(float(w) != 0.0 for w in words[:3]):
                    raise DataError(f"{path}:{no}: a triclinic box (xy xz yz): lbde's domain is a rectangle")
                elif len(words) == 2 and words[1] == "atoms":
                    counts["atoms"] = int(words[0])
            except ValueError:
                raise DataError(f"{path}:{no}: not a number in the header line '{text}'")
            continue
        if section == "Atoms":
            if len(words) not in (7, 10):
                raise DataError(f"{path}:{no}: expected 'id type diameter density x y z' (7 values, or 10 with "
                                f"image flags), got {len(words)}: is the data file atom_style sphere?")
            try:
                aid = int(words[0])
                d, rho, x, y, z = (float(w) for w in words[2:7])
            except ValueError:
                raise DataError(f"{path}:{no}: not a number in '{text}'")
            if aid in atoms:
                raise DataError(f"{path}:{no}: atom id {aid} appears twice")
            if not d > 0:
                raise DataError(f"{path}:{no}: atom {aid}: diameter must be > 0 (got {words[2]})")
            if not rho > 0:
                raise DataError(f"{path}:{no}: atom {aid}: density must be > 0 (got {words[3]})")
            atoms[aid] = (no, d, rho, x, y, z)
        elif section == "Velocities":
            if len(words) != 7:
                raise DataError(f"{path}:{no}: expected 'id vx vy vz wx wy wz' (7 values), got {len(words)}")
            try:
                vid = int(words[0])
                vx, vy, _, _, _, wz = (float(w) for w in words[1:7])
            except ValueError:
                raise DataError(f"{path}:{no}: not a number in '{text}'")
            velocities[vid] = (vx, vy, wz)
    if not atoms:
        raise DataError(f"{path}: no Atoms section (or an empty one)")
    if "atoms" in counts and counts["atoms"] != len(atoms):
        raise DataError(f"{path}: the header says {counts['atoms']} atoms, the Atoms section has {len(atoms)}")
    for k in ("xlo", "ylo"):
        if k not in box:
            raise DataError(f"{path}: no '{k} {k[0]}hi' line in the header")
    missing = sorted(set(atoms) - set(velocities)) if velocities else []
    if missing:
        raise DataError(f"{path}: the Velocities section has no line for atom {missing[0]}")
    zs = {a[5] for a in atoms.values()}
    if max(zs) - min(zs) > 1e-9 * max(1.0, max(abs(z) for z in zs)):
        raise DataError(f"{path}: atoms at z from {min(zs)} to {max(zs)}: lbde's disks lie in one plane")
    return box, atoms, velocities


def convert(path, out, shift=True, length_unit=1.0, density_unit=1.0):
    box, atoms, velocities = read_data(path)
    x0, y0 = (box["xlo"], box["ylo"]) if shift else (0.0, 0.0)
    cols = ["x", "y", "radius", "density"] + (["vx", "vy", "omega"] if velocities else [])
    rows = []
    for aid in sorted(atoms):
        _, d, rho, x, y, _ = atoms[aid]
        row = [(x - x0) * length_unit, (y - y0) * length_unit, 0.5 * d * length_unit, rho * density_unit]
        if velocities:
            vx, vy, wz = velocities[aid]
            row += [vx * length_unit, vy * length_unit, wz]
        rows.append(row)
    text = f"# {len(rows)} disks from the LAMMPS data file {path}\n" + ",".join(cols) + "\n"
    text += "".join(",".join(repr(float(v)) for v in row) + "\n" for row in rows)
    tmp = out + ".tmp"  # never a half-written CSV
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, out)
    lx = (box["xhi"] - box["xlo"]) * length_unit
    ly = (box["yhi"] - box["ylo"]) * length_unit
    return len(rows), lx, ly


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("data", help="LAMMPS data file (atom_style sphere)")
    ap.add_argument("--out", required=True, help="particle CSV to write")
    ap.add_argument("--no-shift", action="store_true", help="keep the coordinates (do not move (xlo, ylo) to 0)")
    ap.add_argument("--length-unit", type=float, default=1.0, help="metres per length unit of the file (1)")
    ap.add_argument("--density-unit", type=float, default=1.0, help="kg/m^3 per density unit of the file (1)")
    a = ap.parse_args(argv)
    try:
        n, lx, ly = convert(a.data, a.out, shift=not a.no_shift, length_unit=a.length_unit,
                            density_unit=a.density_unit)
    except DataError as e:
        print(f"lammps_to_particles: error: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"lammps_to_particles: error: {a.out}: cannot write: {e.strerror}", file=sys.stderr)
        return 2
    print(f"lammps_to_particles: {n} disks -> {a.out}; box domain.lx = {lx!r} m, domain.ly = {ly!r} m"
          + ("" if a.no_shift else " (origin at xlo, ylo)"), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
