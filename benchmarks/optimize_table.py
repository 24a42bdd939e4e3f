#!/usr/bin/env python3
"""Issue 9's table: the seed paper's four meshes at the hand-tweaked sphere counts of Table 1,
SQEM alone and with --optimize, each measured by our exact assessment (100000 samples each way),
beside the paper's tweaked row and the reference editor's automatic mode at the same counts.

    benchmarks/optimize_table.py [--tool build/builder/spheremesh] [--meshes ../shared/meshes]
                                 [--samples 100000] [--extra "..."]

Prints a Markdown table. Times are wall clock of the whole build command's build (SQEM, or SQEM
plus optimisation), as the tool reports them. Meshes absent from --meshes are skipped.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

# name, file, eps, tweaked spheres, paper tweaked (segments, triangles, A->B, B->A),
# reference editor's automatic mode at that count (A->B, B->A), measured exactly (issue 9).
ROWS = [
    ("Foot", "foot.obj", 0.040, 14, (17, 17, 0.85, 0.87), (4.02, 2.58)),
    ("Camel", "camel-reference-4040.obj", 0.040, 23, (26, 7, 1.08, 1.41), (6.41, 2.36)),
    ("Bunny", "bunny250NH.obj", 0.095, 18, (21, 20, 1.05, 1.80), (21.5, 4.06)),
    ("Hand", "hand-1600.obj", 0.035, 38, (44, 20, 0.63, 1.27), (4.84, 2.66)),
]


def run(tool, path, eps, spheres, samples, extra):
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "out.sphere-mesh")
        cmd = [tool, "build", path, "-o", out, "--eps", str(eps), "--spheres", str(spheres),
               "--assess", "--samples", str(samples), "--json"] + extra
        r = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    q = r["assessment"]
    return dict(time=r["time_ms"], seg=r["segments"], tri=r["triangles"], sph=r["spheres"],
                iso=r["isolated_spheres"], ab=q["mesh_to_sphere_mesh"]["max_percent"],
                ba=q["sphere_mesh_to_mesh"]["max_percent"])


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser()
    ap.add_argument("--tool", default=os.path.join(here, "..", "build", "builder", "spheremesh"))
    ap.add_argument("--meshes", default=os.path.join(here, "..", "..", "shared", "meshes"))
    ap.add_argument("--samples", type=int, default=100000)
    ap.add_argument("--extra", default="", help="extra options for the optimised build")
    a = ap.parse_args()
    if not os.path.isdir(a.meshes):
        print("optimize_table: %s not found; skipping" % a.meshes)
        return 0
    print("| input | spheres | | time | segments | triangles | A->B | B->A |")
    print("|---|---|---|---|---|---|---|---|")
    for name, file, eps, spheres, paper, ref in ROWS:
        path = os.path.join(a.meshes, file)
        if not os.path.exists(path):
            print("optimize_table: %s absent; skipped" % path, file=sys.stderr)
            continue
        sq = run(a.tool, path, eps, spheres, a.samples, [])
        op = run(a.tool, path, eps, spheres, a.samples, ["--optimize"] + a.extra.split())
        for label, r in (("SQEM alone", sq), ("SQEM + optimize", op)):
            print("| %s | %d | %s | %.0f ms | %d | %d | %.2f%% | %.2f%% |" %
                  (name if label == "SQEM alone" else "", r["sph"], label, r["time"], r["seg"],
                   r["tri"], r["ab"], r["ba"]))
        print("| | %d | paper, tweaked by hand | minutes | %d | %d | %.2f%% | %.2f%% |" %
              (spheres, paper[0], paper[1], paper[2], paper[3]))
        print("| | %d | reference editor, automatic | | | | %.2f%% | %.2f%% |" %
              (spheres, ref[0], ref[1]))
        sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
