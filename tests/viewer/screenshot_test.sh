#!/usr/bin/env bash
# Smoke and pixel tests of the viewer under a display (run it under xvfb-run, or it skips):
#   tests/viewer/screenshot_test.sh BUILD_DIR SOURCE_DIR WORK_DIR
# 1. spheremesh-viewer-glcheck: depth/pixel checks of the impostors, mesh overlay and blend.
# 2. spheremesh-view --headless --screenshot in every mode writes a PNG of the right size.
# 3. Failure paths: missing file, bad option, no display give one line and a non-zero exit.
# Exit 77 (CTest SKIP_RETURN_CODE) when there is no display.
set -u
build=${1:?build dir}; src=${2:?source dir}; work=${3:?work dir}
view="$build/builder/spheremesh-view"
check="$build/editor/spheremesh-viewer-glcheck"
mkdir -p "$work"
if [ -z "${DISPLAY:-}" ]; then echo "skip: no DISPLAY (run under xvfb-run -a)"; exit 77; fi
source "$src/tests/program_test_lib.sh"

"$check"; rc=$?
if [ $rc -eq 77 ]; then echo "skip: no GL context"; exit 77; fi
[ $rc -eq 0 ] && ok "glcheck" || bad "glcheck (exit $rc)"

write_figure "$work/fig.sphere-mesh"
cat > "$work/quad.obj" <<'OBJ'
v -2 -2 -0.5
v 3 -2 -0.5
v 3 2 -0.5
v -2 2 -0.5
f 1 2 3 4
OBJ
printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\nend_header\n0 0 0.4 0 0 1\n1 0 0.4 0 0 1\n0 1 0.4 0 0 1\n' > "$work/pts.ply"

shot() {  # name, args...
  local name=$1; shift
  local out="$work/$name.png"
  rm -f "$out"
  if "$view" "$work/fig.sphere-mesh" "$@" --headless --screenshot "$out" --width 320 --height 200 >"$work/$name.log" 2>&1 &&
     [ "$(head -c 8 "$out" | od -An -tx1 | tr -d ' ')" = "89504e470d0a1a0a" ] &&
     [ "$(od -An -tu1 -j16 -N8 "$out" | awk '{print $3*256+$4, $7*256+$8}')" = "320 200" ]; then
    ok "screenshot $name"
  else
    bad "screenshot $name: $(tail -1 "$work/$name.log")"
  fi
}
shot boundary
shot structure --structure 1
shot blend --structure 0.5
shot ortho --ortho
shot mesh --mesh "$work/quad.obj" --color-distance
shot points --points "$work/pts.ply"
shot supersampled --supersample 2

printf 'Sphere Mesh 2.0\nDuration: 0 seconds\n2 0 0\n====\n0 0 0 1\n5 0 0 0.5\n' > "$work/pair.sphere-mesh"
out=$("$view" "$work/pair.sphere-mesh" --yaw 0 --pitch 0 --headless --screenshot "$work/pick.png" --width 320 --height 200 --pick 100,100)
echo "$out" | grep -q "picked sphere 0" && ok "pick sphere 0" || bad "pick sphere 0: $out"
out=$("$view" "$work/pair.sphere-mesh" --yaw 0 --pitch 0 --headless --screenshot "$work/pick.png" --width 320 --height 200 --pick 160,20)
echo "$out" | grep -q "picked nothing" && ok "pick nothing" || bad "pick nothing: $out"

expect_fail() {  # description, expected text, args...
  local what=$1 text=$2; shift 2
  local err
  err=$("$view" "$@" 2>&1 >/dev/null); local rc=$?
  if [ $rc -ne 0 ] && echo "$err" | head -1 | grep -q "$text"; then ok "$what"; else bad "$what (exit $rc: $err)"; fi
}
expect_fail "missing model" "no such file" "$work/nope.sphere-mesh" --headless --screenshot "$work/x.png"
expect_fail "missing mesh" "no such file" "$work/fig.sphere-mesh" --mesh "$work/nope.obj" --headless --screenshot "$work/x.png"
expect_fail "unknown option" "unknown option" "$work/fig.sphere-mesh" --bogus
expect_fail "screenshot without headless" "needs --headless" "$work/fig.sphere-mesh" --screenshot "$work/x.png"
err=$(env -u DISPLAY "$view" "$work/fig.sphere-mesh" --headless --screenshot "$work/x.png" 2>&1); rc=$?
[ $rc -ne 0 ] && echo "$err" | grep -q "no display" && ok "no display" || bad "no display (exit $rc: $err)"
[ ! -e "$work/x.png" ] && ok "no PNG left behind on failure" || bad "x.png written on failure"
exit $fail
