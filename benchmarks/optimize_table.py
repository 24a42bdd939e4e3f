#!/usr/bin/env python3
"""Issue 9's table: SQEM alone and SQEM + --optimize at the same sphere count, each measured by our
exact assessment (100000 samples each way), for a list of cases. The seed paper's four meshes come
beside the paper's tweaked row and the reference editor's automatic mode at the same counts; other
meshes (CGAL's collection in data/meshes) have no published row. One screenshot per result (the
sphere-mesh with the target mesh semi-transparent over it) goes to
docs/images/optimize_<name>_{sqem,opt}.png.

    benchmarks/optimize_table.py [--tool build/builder/spheremesh] [--view .../spheremesh-view]
                                 [--meshes ../shared/meshes] [--data data/meshes]
                                 [--samples 100000] [--extra "..."] [--images docs/images]
                                 [--no-images] [--width 480 --height 300]
                                 [CASE ...]

A CASE is NAME=FILE:SPHERES:EPS[:PREDECIMATE] (FILE relative to --meshes, then --data, or a path);
without cases the default list below runs (the paper's four meshes, then eight others). Prints
the Markdown table, then a Markdown block of the image pairs. Times are wall clock of the build
(SQEM, or SQEM plus optimisation), as the tool reports them; the assessment always measures
against the original input, also when it was pre-decimated for the build. Missing meshes are
skipped. Screenshots need a display: without $DISPLAY each one runs under xvfb-run.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

# The paper's Table 1, tweaked by hand (segments, triangles, A->B, B->A), and the reference
# editor's automatic mode at that count (A->B, B->A), measured exactly (issue 9), by file name.
PAPER = {
    "foot.obj": ((17, 17, 0.85, 0.87), (4.02, 2.58)),
    "camel-reference-4040.obj": ((26, 7, 1.08, 1.41), (6.41, 2.36)),
    "bunny250NH.obj": ((21, 20, 1.05, 1.80), (21.5, 4.06)),
    "hand-1600.obj": ((44, 20, 0.63, 1.27), (4.84, 2.66)),
}

# name, file, spheres, eps, predecimate faces (0 = none), kind (for the table).
DEFAULT_CASES = [
    ("Foot", "foot.obj", 14, 0.040, 0, "paper"),
    ("Camel", "camel-reference-4040.obj", 23, 0.040, 0, "paper"),
    ("Bunny", "bunny250NH.obj", 18, 0.095, 0, "paper"),
    ("Hand", "hand-1600.obj", 38, 0.035, 0, "paper"),
    ("Elephant", "elephant.off", 30, 0.040, 0, "animal"),
    ("Cow", "cow.off", 24, 0.040, 0, "animal"),
    ("Fandisk", "fandisk.off", 24, 0.040, 5000, "mechanical, sharp"),
    ("Anchor", "anchor.off", 24, 0.040, 0, "mechanical, genus 4"),
    ("Rotor", "rotor.off", 24, 0.040, 0, "mechanical, thin vanes"),
    ("Cross", "cross.off", 12, 0.040, 0, "flat plate"),
    ("Coupling", "couplingdown.off", 24, 0.040, 0, "flat mechanical disc"),
    ("Knot", "knot1.off", 32, 0.040, 0, "tube, genus 1"),
]


def build(tool, path, out, eps, spheres, predecimate, samples, extra):
    cmd = [tool, "build", path, "-o", out, "--eps", str(eps), "--spheres", str(spheres),
           "--assess", "--samples", str(samples), "--json"] + extra
    if predecimate:
        cmd += ["--predecimate", str(predecimate)]
    r = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    q = r["assessment"]
    return dict(time=r["time_ms"], seg=r["segments"], tri=r["triangles"], sph=r["spheres"],
                iso=r["isolated_spheres"], ab=q["mesh_to_sphere_mesh"]["max_percent"],
                ba=q["sphere_mesh_to_mesh"]["max_percent"],
                kept=r.get("optimize", {}).get("kept_sqem", False))


def screenshot(view, model, mesh, png, width, height):
    cmd = [view, model, "--mesh", mesh, "--headless", "--screenshot", png,
           "--width", str(width), "--height", str(height)]
    if not os.environ.get("DISPLAY"):
        cmd = ["xvfb-run", "-a", "-s", "-screen 0 1280x800x24"] + cmd
    subprocess.run(cmd, check=True, capture_output=True, text=True)


def parse_case(s):
    name, rest = s.split("=", 1)
    parts = rest.split(":")
    return (name, parts[0], int(parts[1]), float(parts[2]),
            int(parts[3]) if len(parts) > 3 else 0, "")


def find(file, dirs):
    if os.path.exists(file):
        return file
    for d in dirs:
        p = os.path.join(d, file)
        if os.path.exists(p):
            return p
    return None


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.join(here, "..")
    ap = argparse.ArgumentParser()
    ap.add_argument("cases", nargs="*", help="NAME=FILE:SPHERES:EPS[:PREDECIMATE]")
    ap.add_argument("--tool", default=os.path.join(root, "build", "builder", "spheremesh"))
    ap.add_argument("--view", default=None, help="spheremesh-view (default: beside --tool)")
    ap.add_argument("--meshes", default=os.path.join(root, "..", "shared", "meshes"))
    ap.add_argument("--data", default=os.path.join(root, "data", "meshes"))
    ap.add_argument("--samples", type=int, default=100000)
    ap.add_argument("--extra", default="", help="extra options for the optimised build")
    ap.add_argument("--images", default=os.path.join(root, "docs", "images"))
    ap.add_argument("--no-images", action="store_true")
    ap.add_argument("--width", type=int, default=480)
    ap.add_argument("--height", type=int, default=300)
    a = ap.parse_args()
    view = a.view or os.path.join(os.path.dirname(a.tool), "spheremesh-view")
    cases = [parse_case(c) for c in a.cases] if a.cases else DEFAULT_CASES
    if not a.no_images:
        os.makedirs(a.images, exist_ok=True)

    print("| input | kind | spheres | | time | segments | triangles | A->B | B->A |")
    print("|---|---|---|---|---|---|---|---|---|")
    pictures = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, file, spheres, eps, predecimate, kind in cases:
            path = find(file, [a.meshes, a.data])
            if path is None:
                print("optimize_table: %s absent; skipped" % file, file=sys.stderr)
                continue
            tag = name.lower()
            outs = {}
            res = {}
            for key, extra in (("sqem", []), ("opt", ["--optimize"] + a.extra.split())):
                outs[key] = os.path.join(tmp, "%s_%s.sphere-mesh" % (tag, key))
                res[key] = build(a.tool, path, outs[key], eps, spheres, predecimate, a.samples,
                                 extra)
            note = " (pre-decimated to %d faces)" % predecimate if predecimate else ""
            for key, label in (("sqem", "SQEM alone"), ("opt", "SQEM + optimize")):
                r = res[key]
                first = key == "sqem"
                if r["kept"]:
                    label += " (kept SQEM)"
                print("| %s | %s | %d | %s | %.0f ms | %d | %d | %.2f%% | %.2f%% |" %
                      (name if first else "", (kind + note) if first else "", r["sph"], label,
                       r["time"], r["seg"], r["tri"], r["ab"], r["ba"]))
            if os.path.basename(file) in PAPER:
                paper, ref = PAPER[os.path.basename(file)]
                print("| | | %d | paper, tweaked by hand | minutes | %d | %d | %.2f%% | %.2f%% |" %
                      (spheres, paper[0], paper[1], paper[2], paper[3]))
                print("| | | %d | reference editor, automatic | | | | %.2f%% | %.2f%% |" %
                      (spheres, ref[0], ref[1]))
            sys.stdout.flush()
            if not a.no_images:
                for key in ("sqem", "opt"):
                    screenshot(view, outs[key], path,
                               os.path.join(a.images, "optimize_%s_%s.png" % (tag, key)),
                               a.width, a.height)
                pictures.append((name, tag, res))

    if pictures:
        rel = os.path.relpath(a.images, here)
        print()
        print("| input | SQEM alone | SQEM + optimize |")
        print("|---|---|---|")
        for name, tag, res in pictures:
            cells = []
            for key in ("sqem", "opt"):
                r = res[key]
                cells.append("![%s %s, %.2f%% / %.2f%%](%s/optimize_%s_%s.png)" %
                             (name, key, r["ab"], r["ba"], rel, tag, key))
            print("| %s | %s | %s |" % (name, cells[0], cells[1]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
