#!/usr/bin/env python3
"""Issue 3, item 9: our whole CAD run against Gmsh's own 2D mesher, same model,
same triangle count, timed in the same run.

    scripts/cad_benchmark.py [--remesh6d build/remesh6d] [--gmsh gmsh]
                             [--target-triangles 20000] MODEL...

For each model: one timed run of `remesh6d MODEL -o out.msh` (load, initial
mesh, remesh, write: the wall time of the process), then Gmsh's own mesher
(`gmsh MODEL -2 -o out.msh`, also the whole process) with Mesh.MeshSizeFactor
tuned by bisection in log space until its triangle count is within --tolerance
of ours; the last, matching Gmsh run is the one timed. Prints a Markdown table.
Not a test: timings depend on the machine and its load.
"""
import argparse
import math
import os
import platform
import re
import subprocess
import sys
import tempfile
import time


def count_triangles(msh):
    """Triangles (element type 2) in an ASCII .msh 4.1 file."""
    n = 0
    with open(msh) as f:
        for line in f:
            if line.startswith("$Elements"):
                blocks = int(f.readline().split()[0])
                for _ in range(blocks):
                    _dim, _tag, etype, count = (int(x) for x in f.readline().split())
                    if etype == 2:
                        n += count
                    for _ in range(count):
                        f.readline()
                break
    return n


def timed(cmd):
    start = time.perf_counter()
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return time.perf_counter() - start, proc


def run_ours(args, model, out):
    seconds, proc = timed([args.remesh6d, model, "-o", out, "--target-triangles",
                           str(args.target_triangles)] + args.extra)
    if proc.returncode not in (0, 1):
        sys.exit("remesh6d failed on %s:\n%s" % (model, proc.stderr))
    return seconds, count_triangles(out), proc.returncode


def run_gmsh(args, model, out, factor):
    seconds, proc = timed([args.gmsh, model, "-2", "-format", "msh41", "-setnumber",
                           "Mesh.MeshSizeFactor", repr(factor), "-o", out, "-v", "2"])
    if proc.returncode != 0:
        sys.exit("gmsh failed on %s:\n%s" % (model, proc.stderr))
    return seconds, count_triangles(out)


def match_gmsh(args, model, out, target):
    """Bisection on log(MeshSizeFactor): the triangle count falls as the factor
    grows (about as factor^-2, which gives the first guesses)."""
    factor = 1.0
    seconds, n = run_gmsh(args, model, out, factor)
    lo, hi = None, None  # factors giving too many / too few triangles
    for _ in range(args.max_runs):
        if abs(n - target) <= args.tolerance * target:
            return factor, seconds, n
        if n > target:
            lo = factor
        else:
            hi = factor
        if lo is not None and hi is not None:
            factor = math.sqrt(lo * hi)
        else:
            factor *= math.sqrt(n / target)
        seconds, n = run_gmsh(args, model, out, factor)
    return factor, seconds, n


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("models", nargs="+")
    p.add_argument("--remesh6d", default="build/remesh6d")
    p.add_argument("--gmsh", default="gmsh")
    p.add_argument("--target-triangles", type=int, default=20000)
    p.add_argument("--tolerance", type=float, default=0.05)
    p.add_argument("--max-runs", type=int, default=12)
    p.add_argument("--extra", nargs=argparse.REMAINDER, default=[],
                   help="further remesh6d options (last on the line)")
    args = p.parse_args()

    print("Machine: %s, %d cores, %s" % (platform.platform(), os.cpu_count(), cpu_name()))
    print("Command: %s\n" % " ".join([sys.argv[0]] + sys.argv[1:]))
    print("| model | remesh6d triangles | remesh6d wall (s) | Gmsh MeshSizeFactor | Gmsh triangles "
          "| Gmsh wall (s) | ratio ours / Gmsh |")
    print("|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for model in args.models:
            ours_out = os.path.join(tmp, "ours.msh")
            gmsh_out = os.path.join(tmp, "gmsh.msh")
            ours_s, ours_n, rc = run_ours(args, model, ours_out)
            factor, gmsh_s, gmsh_n = match_gmsh(args, model, gmsh_out, ours_n)
            print("| %s | %d%s | %.2f | %.4g | %d | %.2f | %.2f |" %
                  (os.path.basename(model), ours_n, " (exit 1)" if rc == 1 else "", ours_s,
                   factor, gmsh_n, gmsh_s, ours_s / gmsh_s))
            sys.stdout.flush()


def cpu_name():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return re.sub(r"\s+", " ", line.split(":", 1)[1]).strip()
    except OSError:
        pass
    return platform.processor()


if __name__ == "__main__":
    main()
