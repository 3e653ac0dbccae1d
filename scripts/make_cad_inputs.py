#!/usr/bin/env python3
"""Builds the generated sample models of cad_inputs/ with Gmsh's OpenCASCADE kernel.

python3-gmsh is not installed on the reference machine, so each model is a small
.geo script run by the gmsh binary (`gmsh model.geo -0 -o model.brep` exports the
OCC shape). Usage: scripts/make_cad_inputs.py [OUT_DIR] (default: cad_inputs/).
Copies of the real files of ../shared/cad are made with --copy-shared DIR.
"""
import argparse
import math
import os
import shutil
import subprocess
import sys
import tempfile

MODELS = {
    # A unit-scale box with every edge filleted: planes, cylinders and sphere
    # corners meeting tangentially (curvature jumps without sharp edges).
    "filleted_box.brep": """
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 2, 1.5, 1};
f() = Fillet{1}{1:12}{0.2};
""",
    # A cylinder whose top rim carries a small fillet: a thin band of high
    # curvature next to a large flat face, the case anisotropy is for.
    "cylinder_small_fillet.brep": """
SetFactory("OpenCASCADE");
Cylinder(1) = {0, 0, 0, 0, 0, 2, 1};
f() = Fillet{1}{1}{0.05};
""",
    # A full torus: one doubly periodic face, two seams meeting at one point.
    "torus.brep": """
SetFactory("OpenCASCADE");
Torus(1) = {0, 0, 0, 1, 0.3};
""",
    "bspline_patch.brep": None,  # built by bspline_patch_geo()
}


def bspline_patch_geo(n=6):
    """An open BSpline patch (a saddle with a bump): OCC's filling of a loop of
    four BSpline curves is a BSpline surface with free boundary curves, no volume.
    (Gmsh 4.8's .geo has no BSplineSurface command, and its ThruSections always
    makes a solid.)"""
    def height(x, y):
        return 1.2 * (x - 0.5) * (y - 0.5) + 0.25 * math.exp(-20 * ((x - 0.5) ** 2 + (y - 0.5) ** 2))

    sides = [lambda s: (s, 0.0), lambda s: (1.0, s), lambda s: (1.0 - s, 1.0), lambda s: (0.0, 1.0 - s)]
    lines = ['SetFactory("OpenCASCADE");']
    tags = []
    for k, side in enumerate(sides):
        row = []
        for i in range(n - 1):  # the last point of a side is the first of the next
            x, y = side(i / (n - 1))
            tag = 100 * k + i + 1
            lines.append(f"Point({tag}) = {{{x!r}, {y!r}, {height(x, y)!r}}};")
            row.append(tag)
        tags.append(row)
    for k in range(4):
        points = tags[k] + [tags[(k + 1) % 4][0]]
        lines.append(f"BSpline({k + 1}) = {{{', '.join(map(str, points))}}};")
    lines += ["Curve Loop(1) = {1, 2, 3, 4};", "Surface(1) = {1};"]
    # The interpolation points would stay in the model as free vertices.
    inner = [t for row in tags for t in row[1:]]
    lines += [f"Delete {{ Point{{{', '.join(map(str, inner))}}}; }}", ""]
    return "\n".join(lines)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="?", default=os.path.join(here, "..", "cad_inputs"))
    parser.add_argument("--gmsh", default="gmsh")
    parser.add_argument("--copy-shared", metavar="DIR", help="also copy every file of DIR")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    if args.copy_shared:
        for name in sorted(os.listdir(args.copy_shared)):
            src = os.path.join(args.copy_shared, name)
            if os.path.isfile(src):
                shutil.copyfile(src, os.path.join(args.out, name))
    with tempfile.TemporaryDirectory() as tmp:
        for name, geo in MODELS.items():
            script = os.path.join(tmp, os.path.splitext(name)[0] + ".geo")
            with open(script, "w") as f:
                f.write(geo if geo is not None else bspline_patch_geo())
            out = os.path.join(args.out, name)
            if os.path.exists(out):
                os.remove(out)
            run = subprocess.run([args.gmsh, script, "-0", "-o", out, "-v", "1"],
                                 capture_output=True, text=True)
            # gmsh exits 0 after errors in a .geo and may still write a partial
            # shape: an "Error" line on stderr is a failure.
            if run.returncode != 0 or "Error" in run.stderr or not os.path.exists(out):
                sys.exit(f"make_cad_inputs: {name}: gmsh failed: {run.stderr.strip()}")
            print(f"wrote {out}")


if __name__ == "__main__":
    main()
