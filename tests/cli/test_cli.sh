#!/usr/bin/env bash
# Drives the spheremesh binary through its success and failure paths: each failure must be one
# line on stderr naming the problem, a non-zero exit, and no output file left behind (an existing
# output must survive unchanged).
#   test_cli.sh SPHEREMESH SOURCE_DIR WORK_DIR
set -u
tool=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
pass=0 fail=0

ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }

# expect_fail NAME PATTERN CMD... : non-zero exit, exactly one stderr line matching PATTERN.
expect_fail() {
  local name=$1 pattern=$2; shift 2
  "$@" >out.txt 2>err.txt; local rc=$?
  local lines; lines=$(wc -l <err.txt)
  if [ $rc -eq 0 ]; then bad "$name: exit 0"; return; fi
  if [ "$lines" -ne 1 ]; then bad "$name: $lines stderr lines: $(cat err.txt)"; return; fi
  if ! grep -qE "$pattern" err.txt; then bad "$name: stderr '$(cat err.txt)' lacks /$pattern/"; return; fi
  ok
}
# expect_ok NAME CMD... : exit 0.
expect_ok() {
  local name=$1; shift
  if "$@" >out.txt 2>err.txt; then ok; else bad "$name: exit $? $(cat err.txt)"; fi
}

cat >ref.sphere-mesh <<'SM'
Sphere Mesh 2.0
Duration: 12.5 seconds
4 1 2
==========================================
0 0 0 1
2 0 0 0.5
0 2 0 0.5
5 5 5 0.25
0 1 2
0 1
2 3
SM

# --- overview and help
expect_ok "no-args-help" "$tool" --help
grep -q "info" out.txt && ok || bad "overview lists info"
for c in info convert; do
  expect_ok "$c --help" "$tool" $c --help
  grep -q "usage: spheremesh $c" out.txt && ok || bad "$c --help shows usage"
done
expect_fail "unknown-command" "unknown command" "$tool" frobnicate
expect_fail "unknown-option" "unknown option" "$tool" info ref.sphere-mesh --bogus

# --- info
expect_ok "info-ref" "$tool" info ref.sphere-mesh
grep -qE "^spheres +4 \(0 isolated\)" out.txt && ok || bad "info counts spheres: $(cat out.txt)"
grep -qE "^segments +2" out.txt && ok || bad "info counts segments"
grep -qE "^triangles +1" out.txt && ok || bad "info counts triangles"
grep -qE "^canonical +no" out.txt && ok || bad "info notices segment 0-1 is a triangle side"
expect_ok "info-json" "$tool" info ref.sphere-mesh --json
grep -q '"spheres": 4' out.txt && grep -q '"canonical_segments": 1' out.txt && ok || bad "info --json: $(cat out.txt)"

expect_fail "info-missing" "no such file" "$tool" info nothere.sphere-mesh
mkdir -p adir.sphere-mesh
expect_fail "info-directory" "directory" "$tool" info adir.sphere-mesh
printf 'Sphere Mesh 2.0\nDuration: 1 seconds\n3 0 0\n====\n0 0 0 1\n' >trunc.sphere-mesh
expect_fail "info-truncated" "trunc.sphere-mesh" "$tool" info trunc.sphere-mesh
printf 'Sphere Mesh 2.0\nDuration: 1 seconds\n2000000000 0 0\n====\n0 0 0 1\n' >absurd.sphere-mesh
expect_fail "info-absurd-count" "absurd.sphere-mesh" "$tool" info absurd.sphere-mesh
printf 'Sphere Mesh 2.0\nDuration: 1 seconds\n1 0 0\n====\n0 0 0 -1\n' >neg.sphere-mesh
expect_fail "info-negative-radius" "negative" "$tool" info neg.sphere-mesh
printf 'Sphere Mesh 2.0\nDuration: 1 seconds\n1 0 0\n====\n0 nan 0 1\n' >nan.sphere-mesh
expect_fail "info-nan" "nan.sphere-mesh" "$tool" info nan.sphere-mesh
printf 'Sphere Mesh 2.0\nDuration: 1 seconds\n2 0 1\n====\n0 0 0 1\n1 0 0 1\n0 5\n' >range.sphere-mesh
expect_fail "info-index-out-of-range" "out of range" "$tool" info range.sphere-mesh
: >empty.sphere-mesh
expect_fail "info-empty-file" "empty.sphere-mesh" "$tool" info empty.sphere-mesh
echo "hello" >garbage.xyz
expect_fail "info-not-a-sphere-mesh" "not a sphere-mesh" "$tool" info garbage.xyz
if [ "$(id -u)" -ne 0 ]; then
  cp ref.sphere-mesh unreadable.sphere-mesh && chmod 000 unreadable.sphere-mesh
  expect_fail "info-unreadable" "cannot read|denied" "$tool" info unreadable.sphere-mesh
fi

# --- convert: every format to every other, counts preserved
for ext in ply gltf glb sphere-mesh; do
  expect_ok "convert-to-$ext" "$tool" convert ref.sphere-mesh "conv.$ext"
  expect_ok "info-$ext" "$tool" info "conv.$ext" --json
  grep -q '"spheres": 4' out.txt && grep -q '"triangles": 1' out.txt && ok || bad "convert $ext keeps counts: $(cat out.txt)"
done
expect_ok "convert-ascii-ply" "$tool" convert conv.glb ascii.ply --ascii
head -3 ascii.ply | grep -q "format ascii" && ok || bad "--ascii writes ASCII PLY"
expect_ok "convert-canonical" "$tool" convert ref.sphere-mesh canon.sphere-mesh --canonical
sed -n 3p canon.sphere-mesh | grep -q "^4 1 1$" && ok || bad "--canonical drops the side segment: $(sed -n 3p canon.sphere-mesh)"

# An existing output survives a failed conversion, and no temporary is left.
cp ref.sphere-mesh keep.ply.orig; "$tool" convert ref.sphere-mesh keep.ply >/dev/null; cp keep.ply keep.before
expect_fail "convert-bad-input-keeps-output" "trunc.sphere-mesh" "$tool" convert trunc.sphere-mesh keep.ply
cmp -s keep.ply keep.before && ok || bad "existing output changed by a failed convert"
expect_fail "convert-unwritable" "cannot write|No such file" "$tool" convert ref.sphere-mesh no/such/dir/x.ply
expect_fail "convert-output-is-directory" "directory" "$tool" convert ref.sphere-mesh adir.sphere-mesh
expect_fail "convert-unknown-output-ext" "extension|format" "$tool" convert ref.sphere-mesh out.xyz
[ ! -e out.xyz ] && ok || bad "unknown output extension left a file"
ls -a | grep -q '\.tmp' && bad "temporary files left: $(ls -a | grep tmp)" || ok

# --- query: exact answers on the reference model (sphere 0: centre 0, radius 1)
printf '3 0 0\n# comment\n\n0 0 0\n' >points.txt
expect_ok "query-points" "$tool" query ref.sphere-mesh --points points.txt
[ "$(wc -l <out.txt)" -eq 2 ] && ok || bad "query prints one line per point: $(cat out.txt)"
awk 'NR==1 { exit !($1 > 0.49 && $1 < 0.51) }' out.txt && ok || bad "query distance at (3,0,0) is 0.5: $(head -1 out.txt)"
awk 'NR==2 { exit !($1 < -0.99 && $1 > -1.01) }' out.txt && ok || bad "query depth at the centre is -1: $(sed -n 2p out.txt)"
printf -- '-5 0 0 1 0 0\n0 0 0 0 0 1\n0 -9 9 0 0 1\n' >rays.txt
expect_ok "query-rays" "$tool" query ref.sphere-mesh --rays rays.txt
awk 'NR==1 { exit !($1 > 3.99 && $1 < 4.01 && $NF == "enter") }' out.txt && ok || bad "ray from -5 enters at t=4: $(head -1 out.txt)"
sed -n 2p out.txt | grep -q "exit$" && ok || bad "ray from inside reports its exit: $(sed -n 2p out.txt)"
sed -n 3p out.txt | grep -q "miss" && ok || bad "ray far away misses: $(sed -n 3p out.txt)"
printf '1 2\n' >badpoints.txt
expect_fail "query-bad-line" "badpoints.txt:1" "$tool" query ref.sphere-mesh --points badpoints.txt
printf '0 0 0 0 0 nan\n' >badrays.txt
expect_fail "query-nan-ray" "badrays.txt:1" "$tool" query ref.sphere-mesh --rays badrays.txt
expect_fail "query-missing-points" "no such file" "$tool" query ref.sphere-mesh --points nothere.txt
expect_fail "query-needs-input" "points|rays" "$tool" query ref.sphere-mesh

echo "cli: $pass passed, $fail failed"
[ $fail -eq 0 ]
