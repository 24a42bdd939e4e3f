#!/usr/bin/env python3
"""Reproduces the automatic rows of the seed paper's Table 1 with our builder, and measures each
result with our exact assessment; optionally cross-checks the sphere-mesh -> mesh figure with
MeshLab's Hausdorff filter (the paper's own tool) on our boundary point cloud.

    benchmarks/table1.py [--tool build/builder/spheremesh] [--meshes ../shared/meshes]
                         [--samples 100000] [--meshlab] [--extra "--optimize"]

Prints a Markdown table (ours beside the paper's row). Meshes absent from --meshes are skipped.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile

# Table 1 of the seed paper (automatic rows): faces, eps, time, segments, triangles, spheres,
# A->B %, B->A %. Its segment/triangle counts include duplicates.
PAPER = [
    ("Foot", "foot.obj", 510, 0.040, "30 ms", 130, 126, 64, 0.87, 0.88),
    ("Camel", "camel-reference-4040.obj", 4040, 0.040, "1988 ms", 533, 176, 66, 0.87, 1.11),
    ("Bunny", "bunny250NH.obj", 260, 0.095, "28 ms", 66, 42, 24, 1.88, 1.24),
    ("Hand", "hand-1600.obj", 1600, 0.035, "296 ms", 332, 144, 74, 0.61, 1.20),
]
# The reference editor's automatic output, measured exactly on this kind of machine (issue 4).
REFERENCE = {"Foot": (3.71, 7.71), "Camel": (4.20, 10.42), "Bunny": (22.1, 12.7), "Hand": (3.19, 2.46)}


def obj_to_ply(obj_path, ply_path):
    """MeshLab as packaged by Debian cannot read OBJ: write the triangles as ASCII PLY."""
    vs, fs = [], []
    with open(obj_path) as f:
        for line in f:
            p = line.split()
            if not p:
                continue
            if p[0] == "v":
                vs.append(p[1:4])
            elif p[0] == "f":
                idx = [int(t.split("/")[0]) for t in p[1:]]
                idx = [i - 1 if i > 0 else len(vs) + i for i in idx]
                for k in range(1, len(idx) - 1):
                    fs.append((idx[0], idx[k], idx[k + 1]))
    with open(ply_path, "w") as f:
        f.write("ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
                "property float z\nelement face %d\nproperty list uchar int vertex_indices\n"
                "end_header\n" % (len(vs), len(fs)))
        for v in vs:
            f.write(" ".join(v) + "\n")
        for t in fs:
            f.write("3 %d %d %d\n" % t)


MLX = """<!DOCTYPE FilterScript>
<FilterScript>
 <filter name="Hausdorff Distance">
  <Param type="RichMesh" value="1" name="SampledMesh"/>
  <Param type="RichMesh" value="0" name="TargetMesh"/>
  <Param type="RichBool" value="false" name="SaveSample"/>
  <Param type="RichBool" value="true" name="SampleVert"/>
  <Param type="RichBool" value="false" name="SampleEdge"/>
  <Param type="RichBool" value="false" name="SampleFauxEdge"/>
  <Param type="RichBool" value="false" name="SampleFace"/>
  <Param type="RichInt" value="%d" name="SampleNum"/>
  <Param type="RichAbsPerc" value="%g" min="0" max="%g" name="MaxDist"/>
 </filter>
</FilterScript>
"""


def meshlab_max(mesh_ply, cloud_ply, n, diag):
    """Max distance from the cloud's vertices to the mesh, by meshlabserver under xvfb-run."""
    with tempfile.TemporaryDirectory() as d:
        script = os.path.join(d, "h.mlx")
        with open(script, "w") as f:
            f.write(MLX % (n, diag, diag))
        out = subprocess.run(["xvfb-run", "-a", "meshlabserver", "-i", mesh_ply, "-i", cloud_ply,
                              "-s", script], capture_output=True, text=True, timeout=600)
        text = out.stdout + out.stderr
        for line in text.splitlines():
            # "min : 0.000000   max 1.234567   mean : ...  RMS : ..."
            if "max" in line and "mean" in line and "RMS" in line:
                parts = line.replace(":", " ").split()
                return float(parts[parts.index("max") + 1])
        raise RuntimeError("meshlabserver gave no Hausdorff line:\n" + text[-2000:])


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser()
    ap.add_argument("--tool", default=os.path.join(here, "..", "build", "builder", "spheremesh"))
    ap.add_argument("--meshes", default=os.path.join(here, "..", "..", "shared", "meshes"))
    ap.add_argument("--samples", type=int, default=100000)
    ap.add_argument("--meshlab", action="store_true", help="cross-check B->A with meshlabserver")
    ap.add_argument("--extra", default="", help="extra options for 'spheremesh build'")
    a = ap.parse_args()
    if not os.path.isdir(a.meshes):
        print("table1: %s not found; skipping" % a.meshes)
        return 0
    rows = []
    work = tempfile.mkdtemp()
    for name, file, faces, eps, ptime, pseg, ptri, psph, pab, pba in PAPER:
        path = os.path.join(a.meshes, file)
        if not os.path.exists(path):
            print("table1: %s absent; skipped" % path, file=sys.stderr)
            continue
        out = os.path.join(work, name + ".sphere-mesh")
        cmd = [a.tool, "build", path, "-o", out, "--eps", str(eps), "--spheres", str(psph),
               "--assess", "--samples", str(a.samples), "--json"] + a.extra.split()
        r = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
        q = r["assessment"]
        row = dict(name=name, faces=faces, eps=eps, time=r["time_ms"], seg=r["segments"],
                   tri=r["triangles"], sph=r["spheres"], ab=q["mesh_to_sphere_mesh"]["max_percent"],
                   ba=q["sphere_mesh_to_mesh"]["max_percent"], paper=(ptime, pseg, ptri, psph, pab, pba),
                   ref=REFERENCE[name], cmd=" ".join(cmd))
        if a.meshlab and shutil.which("meshlabserver"):
            cloud = os.path.join(work, name + "-cloud.ply")
            subprocess.run([a.tool, "sample", out, "-o", cloud, "--count", str(a.samples), "--ascii"],
                           check=True, capture_output=True)
            mesh_ply = os.path.join(work, name + ".ply")
            obj_to_ply(path, mesh_ply)
            diag = q["diagonal"]
            row["meshlab_ba"] = 100.0 * meshlab_max(mesh_ply, cloud, a.samples, diag) / diag
        rows.append(row)
    print("| input | faces | eps | | time | segments | triangles | spheres | A->B | B->A |%s" %
          (" MeshLab B->A |" if a.meshlab else ""))
    print("|---|---|---|---|---|---|---|---|---|---|%s" % ("---|" if a.meshlab else ""))
    for r in rows:
        p = r["paper"]
        ml = (" %.2f%% |" % r["meshlab_ba"]) if "meshlab_ba" in r else (" |" if a.meshlab else "")
        print("| %s | %d | %.3f | ours | %.1f ms | %d | %d | %d | %.2f%% | %.2f%% |%s" %
              (r["name"], r["faces"], r["eps"], r["time"], r["seg"], r["tri"], r["sph"], r["ab"], r["ba"], ml))
        print("| | | | paper | %s | %d | %d | %d | %.2f%% | %.2f%% |%s" %
              (p[0], p[1], p[2], p[3], p[4], p[5], " |" if a.meshlab else ""))
        print("| | | | reference editor | | | | | %.2f%% | %.2f%% |%s" %
              (r["ref"][0], r["ref"][1], " |" if a.meshlab else ""))
    shutil.rmtree(work)
    return 0


if __name__ == "__main__":
    sys.exit(main())
