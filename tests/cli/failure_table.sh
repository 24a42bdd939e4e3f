#!/usr/bin/env bash
# Prints, as a Markdown table, what each spheremesh command answers to bad files and paths:
# the case, the command, the exit status and the one line it printed. tests/README.md holds its
# output; tests/cli/test_cli.sh asserts the same behaviour.
#   failure_table.sh SPHEREMESH MESH.obj
set -u
tool=$(realpath "$1") mesh=$(realpath "$2")
work=$(mktemp -d) && cd "$work" || exit 1
printf 'Sphere Mesh 2.0\nDuration: 1 seconds\n2 0 1\n====================\n0 0 0 1\n2 0 0 0.5\n0 1\n' >good.sphere-mesh
printf 'Sphere Mesh 2.0\nDuration: 1 seconds\n3 0 0\n====\n0 0 0 1\n' >truncated.sphere-mesh
printf 'Sphere Mesh 2.0\nDuration: 1 seconds\n2000000000 0 0\n====\n0 0 0 1\n' >absurd.sphere-mesh
printf 'Sphere Mesh 2.0\nDuration: 1 seconds\n1 0 0\n====\n0 nan 0 1\n' >nan.sphere-mesh
printf 'Sphere Mesh 2.0\nDuration: 1 seconds\n1 0 0\n====\n0 0 0 -1\n' >negative.sphere-mesh
printf 'Sphere Mesh 2.0\nDuration: 1 seconds\n2 0 1\n====\n0 0 0 1\n1 0 0 1\n0 5\n' >range.sphere-mesh
: >empty.sphere-mesh
: >empty.obj
printf 'v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n' >nan.obj
printf 'v 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 2 3\n' >coincident.obj
head -c 300 good.sphere-mesh >/dev/null
"$tool" convert good.sphere-mesh good.glb >/dev/null
head -c 40 good.glb >truncated.glb
mkdir adir
cp good.sphere-mesh unreadable.sphere-mesh && chmod 000 unreadable.sphere-mesh
cp good.sphere-mesh existing.ply
printf '0 0 0\n1 2\n' >short.points
printf '0 0 0 nan 0 1\n' >nan.rays
printf 'select 0 1\ncollapse\nfrobnicate 3\n' >bad.script
printf 'select 7\n' >range.script

row() {
  local what=$1; shift
  local out rc
  out=$("$@" 2>&1 >/dev/null | head -3 | tr "\n" " ")
  "$@" >/dev/null 2>&1; rc=$?
  printf '| %s | `%s` | %d | %s |\n' "$what" "$(echo "$*" | sed "s#$tool#spheremesh#; s#$mesh#MESH.obj#")" "$rc" "${out:-(nothing)}"
}
echo "| case | command | exit | message |"
echo "|---|---|---|---|"
row "missing file" "$tool" info nothere.sphere-mesh
row "a directory" "$tool" info adir
row "unreadable file (as root: readable)" "$tool" info unreadable.sphere-mesh
row "empty file" "$tool" info empty.sphere-mesh
row "truncated text" "$tool" info truncated.sphere-mesh
row "absurd count" "$tool" info absurd.sphere-mesh
row "NaN coordinate" "$tool" info nan.sphere-mesh
row "negative radius" "$tool" info negative.sphere-mesh
row "index out of range" "$tool" info range.sphere-mesh
row "truncated GLB" "$tool" info truncated.glb
row "unknown output extension" "$tool" convert good.sphere-mesh out.xyz
row "output folder missing" "$tool" convert good.sphere-mesh no/such/dir/out.ply
row "output is a directory" "$tool" convert good.sphere-mesh adir
row "bad input, existing output kept" "$tool" convert truncated.sphere-mesh existing.ply
row "empty mesh" "$tool" build empty.obj -o out.sphere-mesh
row "NaN vertex" "$tool" build nan.obj -o out.sphere-mesh
row "all-coincident vertices" "$tool" build coincident.obj -o out.sphere-mesh
row "missing mesh" "$tool" build nothere.obj -o out.sphere-mesh
row "unwritable build output" "$tool" build "$mesh" -o /proc/out.sphere-mesh --spheres 10
row "bad option value" "$tool" build "$mesh" -o out.sphere-mesh --spheres -3
row "assess, missing model" "$tool" assess "$mesh" nothere.sphere-mesh
row "sample, not .ply" "$tool" sample good.sphere-mesh -o cloud.txt
row "query, missing points file" "$tool" query good.sphere-mesh --points nothere.txt
row "query, a short points line" "$tool" query good.sphere-mesh --points short.points
row "query, NaN ray direction" "$tool" query good.sphere-mesh --rays nan.rays
# The GL programs, where this build has them (spheremesh runs them from its own folder).
if [ -x "$(dirname "$tool")/spheremesh-edit" ]; then
  row "edit, missing script" "$tool" edit good.sphere-mesh --headless --script nothere.txt --output out.sphere-mesh
  row "edit, unknown operation" "$tool" edit good.sphere-mesh --headless --script bad.script --output out.sphere-mesh
  row "edit, index out of range" "$tool" edit good.sphere-mesh --headless --script range.script --output out.sphere-mesh
  row "edit, bad model" "$tool" edit truncated.sphere-mesh --headless --output out.sphere-mesh
fi
if [ -x "$(dirname "$tool")/spheremesh-view" ]; then
  row "view, missing model" "$tool" view nothere.sphere-mesh --headless --screenshot out.png
  row "view, bad target mesh" "$tool" view good.sphere-mesh --mesh nan.obj --headless --screenshot out.png
fi
if [ -x "$(dirname "$tool")/spheremesh-cloth" ]; then
  row "cloth demo, bad frame count" "$tool" cloth --headless --frames -5
fi
echo
ls out.* out.png cloud.* 2>/dev/null | sed 's/^/left behind: /'
cmp -s good.sphere-mesh existing.ply && echo "existing.ply unchanged after the failed convert"
rm -rf "$work"
