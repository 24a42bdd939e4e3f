#!/usr/bin/env python3
"""Collision queries beside Bullet: runs bench_raycast, bench_pair and bench_world (built in
BUILD/benchmarks) and prints one table: ours, Bullet's, the ratio, and both errors against the
oracle (or, for Bullet, against our exact answer). Each figure is the median of --repetitions
runs of CPU-time throughput, so load from other processes on a shared machine matters less
(ratios come from the same binary, run back to back).

    cmake --build build -j --target bench_raycast bench_pair bench_world
    python3 benchmarks/collision_table.py build [--repetitions 5] [--json out.json]
                                                [--programs bench_raycast ...]

--programs keeps only the rows of the named programs (e.g. to compare an older bench_raycast
binary, alone in BUILD/benchmarks, against the current one).
"""
import argparse
import json
import os
import subprocess
import sys

# (label, ours benchmark, Bullet benchmark)
ROWS = [
    ("rays, 60-primitive shape vs Bullet compound of multi-spheres",
     "bench_raycast", "BM_Raycast_Ours_Procedural", "BM_Raycast_BulletCompound_Procedural"),
    ("rays, camel proxy vs Bullet btBvhTriangleMeshShape (4040 faces)",
     "bench_raycast", "BM_Raycast_Ours_CamelProxy", "BM_Raycast_BulletTriangleMesh_Camel"),
    ("rays, camel proxy vs Bullet compound of the proxy",
     "bench_raycast", "BM_Raycast_Ours_CamelProxy", "BM_Raycast_BulletCompound_CamelProxy"),
    ("tapered-capsule pair distance vs btGjkPairDetector (+EPA)",
     "bench_pair", "BM_TaperedCapsulePair_Ours", "BM_TaperedCapsulePair_BulletGjk"),
    ("world of 10k bodies: closest-hit rays vs btDbvtBroadphase world",
     "bench_world", "BM_WorldRaycast_Ours", "BM_WorldRaycast_Bullet"),
    ("world of 10k bodies: move 10% + all pairs vs btDbvtBroadphase",
     "bench_world", "BM_WorldPairsStep_Ours", "BM_WorldPairsStep_Bullet"),
]

ERROR_KEYS = ["err_vs_oracle", "err_vs_exact", "false_hits", "missed_hits", "pairs_off_by_1cm",
              "off_by_1cm", "disagree_vs_oracle"]


def run(build, program, reps):
    exe = os.path.join(build, "benchmarks", program)
    if not os.path.exists(exe):
        sys.exit(f"{exe} not found: build it first (see the docstring)")
    out = subprocess.run([exe, "--benchmark_format=json", f"--benchmark_repetitions={reps}",
                          "--benchmark_report_aggregates_only=true"],
                         check=True, capture_output=True, text=True).stdout
    results = {}
    for b in json.loads(out)["benchmarks"]:
        if b.get("aggregate_name") == "median":
            results[b["run_name"]] = b
        elif b.get("run_type") == "iteration" and reps == 1:  # no aggregates for one run
            results[b["run_name"]] = b
    return results


def describe(b):
    if b is None:
        return "-"
    keys = [k for k in ERROR_KEYS if k in b]
    return ", ".join(f"{k}={b[k]:.3g}" for k in keys) or "-"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("build", help="the CMake build folder")
    ap.add_argument("--repetitions", type=int, default=5)
    ap.add_argument("--json", help="also write the rows as JSON to this file")
    ap.add_argument("--programs", nargs="+", help="only the rows of these programs")
    args = ap.parse_args()
    cache = {}
    rows = []
    for label, program, ours, peer in ROWS:
        if args.programs and program not in args.programs:
            continue
        if program not in cache:
            cache[program] = run(args.build, program, args.repetitions)
        res = cache[program]
        o, p = res.get(ours), res.get(peer)
        ro = o.get("items_per_second") if o else None
        rp = p.get("items_per_second") if p else None
        rows.append({"case": label, "ours_per_s": ro, "bullet_per_s": rp,
                     "ratio": ro / rp if ro and rp else None,
                     "ours_error": describe(o), "bullet_error": describe(p)})
    width = max(len(r["case"]) for r in rows)
    print(f"{'case':<{width}}  {'ours/s':>10}  {'Bullet/s':>10}  {'ratio':>6}  errors (ours | Bullet)")
    for r in rows:
        f = lambda v: f"{v:10.4g}" if v else f"{'-':>10}"
        ratio = f"{r['ratio']:6.2f}" if r["ratio"] else f"{'-':>6}"
        print(f"{r['case']:<{width}}  {f(r['ours_per_s'])}  {f(r['bullet_per_s'])}  {ratio}  "
              f"{r['ours_error']} | {r['bullet_error']}")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(rows, fh, indent=2)


if __name__ == "__main__":
    main()
