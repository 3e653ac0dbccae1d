#!/usr/bin/env python3
"""Remesh every model of cad_inputs/ with the default options and print one
Markdown row per model: exit status, triangles, wall time, smallest and mean 6D
angle, inverted triangles and the patches below the quality asked.

    scripts/cad_models_table.py [--remesh6d build/remesh6d] [--work DIR]
                                [--threads N] [-- extra remesh6d options]

Each run writes DIR/MODEL.msh, DIR/MODEL.json (--report) and DIR/MODEL.log.
Not a test: the figures feed docs/cad_models.md and the closing notes.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXTENSIONS = (".brep", ".stp", ".step", ".igs", ".iges")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--remesh6d", default=os.path.join(ROOT, "build", "remesh6d"))
    ap.add_argument("--work", default="/tmp/remesh6d-cad-models")
    ap.add_argument("--threads", type=int, default=0, help="0: remesh6d's default (all cores)")
    ap.add_argument("--timeout", type=int, default=600)
    ap.add_argument("extra", nargs="*", help="more remesh6d options (after --)")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    inputs = os.path.join(ROOT, "cad_inputs")
    models = sorted(m for m in os.listdir(inputs) if m.lower().endswith(EXTENSIONS))

    print("| model | exit | triangles | seconds | min 6D angle | mean min 6D angle "
          "| inverted | patches below the quality asked |")
    print("|---|---|---|---|---|---|---|---|")
    for m in models:
        msh = os.path.join(a.work, m + ".msh")
        report = os.path.join(a.work, m + ".json")
        for stale in (msh, report):
            if os.path.exists(stale):
                os.remove(stale)
        cmd = [a.remesh6d, os.path.join(inputs, m), "-o", msh, "--report", report, "-v", "1"]
        if a.threads:
            cmd += ["--threads", str(a.threads)]
        cmd += a.extra
        start = time.monotonic()
        try:
            p = subprocess.run(cmd, capture_output=True, text=True, timeout=a.timeout)
            rc, log = p.returncode, p.stdout + p.stderr
        except subprocess.TimeoutExpired:
            rc, log = "timeout", ""
        seconds = time.monotonic() - start
        with open(os.path.join(a.work, m + ".log"), "w") as f:
            f.write(log)
        degraded = re.findall(r"surface (\d+): below the quality asked", log)
        if os.path.exists(report):
            r = json.load(open(report))
            print("| %s | %s | %d | %.1f | %.2f | %.2f | %d | %s |" % (
                m, rc, r["triangles"], seconds, r["min_6d_angle"], r["mean_min_6d_angle"],
                r["inverted"], len(degraded) if degraded else "-"))
        else:
            print("| %s | %s | - | %.1f | - | - | - | %s |" % (m, rc, seconds, log.strip()[-80:]))
        sys.stdout.flush()


if __name__ == "__main__":
    main()
