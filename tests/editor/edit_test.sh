#!/usr/bin/env bash
# Program tests of spheremesh-edit (issue 8):
#   tests/editor/edit_test.sh BUILD_DIR SOURCE_DIR WORK_DIR
# 1. --script runs every operation headless, --output saves, --assess prints both distances.
# 2. A bad script fails with "FILE:LINE: ..." and exit 1, leaving no output file.
# 3. Autosave recovery: a MODEL.autosave is noted, --recover loads it, --discard-autosave deletes it.
# 4. `spheremesh edit` runs the editor.
# 5. Under a display (xvfb-run -a): --headless --screenshot in boundary, structure, ortho,
#    colour-by-distance and help-overlay modes writes PNGs of the right size (skipped, not
#    failed, without a display or GL context).
set -u
build=${1:?build dir}; src=${2:?source dir}; work=${3:?work dir}
edit="$build/builder/spheremesh-edit"
cli="$build/builder/spheremesh"
mkdir -p "$work"
# Absolute paths: the tests run from inside the work folder.
build=$(cd "$build" && pwd); work=$(cd "$work" && pwd)
edit="$build/builder/spheremesh-edit"
cli="$build/builder/spheremesh"
source "$src/tests/program_test_lib.sh"

write_figure "$work/fig.sphere-mesh"
# A closed box around the figure: the target mesh.
cat > "$work/box.obj" <<'OBJ'
v -1.3 -0.8 -0.5
v 2.3 -0.8 -0.5
v -1.3 1.5 -0.5
v 2.3 1.5 -0.5
v -1.3 -0.8 0.6
v 2.3 -0.8 0.6
v -1.3 1.5 0.6
v 2.3 1.5 0.6
f 1 3 2
f 2 3 4
f 5 6 7
f 6 8 7
f 1 2 5
f 2 6 5
f 3 7 4
f 4 7 8
f 1 5 3
f 3 5 7
f 2 4 6
f 4 8 6
OBJ
cat > "$work/all.txt" <<'TXT'
# every operation once, with the counts after it
select 3
duplicate 0 0.4 0
expect spheres 6 segments 3 selected 1
select 0 1
triangle 0 -0.8 0
expect spheres 7 triangles 2
select 3 5
disconnect
expect segments 2
connect
expect segments 3
select 1 2 3
connect
expect triangles 3
select 6
move 0.1 0 0
moveto 0.5 -0.7 0
radius 0.2
radius *1.5
radius +0.05
radius -0.05
delete
expect spheres 6
select 3 5
collapse
expect spheres 5 selected 1
auto 2
expect spheres 3
undo
expect spheres 5
redo
undo 2
expect spheres 6
redo 2
expect spheres 3
assess 2000
print
save out_mid.sphere-mesh
TXT

out=$(cd "$work" && "$edit" fig.sphere-mesh --mesh box.obj --script all.txt --headless --output out.ply --assess --samples 2000 2>&1); rc=$?
if [ $rc -eq 0 ] && echo "$out" | grep -q "A->B" && [ -s "$work/out.ply" ] && [ -s "$work/out_mid.sphere-mesh" ]; then
  ok "script: every operation, save, assess"
else
  bad "script (exit $rc): $out"
fi
n=$(sed -n 3p "$work/out_mid.sphere-mesh" | awk '{print $1}')
[ "$n" = "3" ] && ok "saved mid-script mesh has 3 spheres" || bad "saved mid-script mesh: '$n' spheres"

expect_fail() {  # description, expected text in the first line, args...
  local what=$1 text=$2; shift 2
  local err; err=$(cd "$work" && "$edit" "$@" 2>&1 >/dev/null); local rc=$?
  if [ $rc -ne 0 ] && echo "$err" | head -1 | grep -qF -- "$text"; then ok "$what"; else bad "$what (exit $rc: $err)"; fi
}
printf 'select 0 1\ncollapse\nfrobnicate 3\n' > "$work/bad_verb.txt"
rm -f "$work/never.sphere-mesh"
expect_fail "unknown operation names file:line" "bad_verb.txt:3: unknown operation 'frobnicate'" \
  fig.sphere-mesh --script bad_verb.txt --headless --output never.sphere-mesh
[ ! -e "$work/never.sphere-mesh" ] && ok "no output after a bad script" || bad "output written after a bad script"
printf 'select 1\ncollapse\n' > "$work/bad_sel.txt"
expect_fail "bad selection names file:line" "bad_sel.txt:2: collapse needs 2 selected spheres, 1 selected" \
  fig.sphere-mesh --script bad_sel.txt --headless
printf 'move 1 zero 0\n' > "$work/bad_num.txt"
expect_fail "bad number names file:line" "bad_num.txt:1: move: 'zero' is not a number" fig.sphere-mesh --script bad_num.txt --headless
printf 'auto 3\n' > "$work/auto.txt"
expect_fail "auto without target" "auto.txt:1: auto collapse needs a target mesh" fig.sphere-mesh --script auto.txt --headless
expect_fail "missing model" "no such file" nope.sphere-mesh --headless
expect_fail "missing script" "no such file" fig.sphere-mesh --script nope.txt --headless
expect_fail "unknown option" "unknown option" fig.sphere-mesh --bogus
expect_fail "screenshot without headless" "needs --headless" fig.sphere-mesh --screenshot x.png

# Recovery: an autosave that differs from the model.
cp "$work/fig.sphere-mesh" "$work/rec.sphere-mesh"
cp "$work/out_mid.sphere-mesh" "$work/rec.sphere-mesh.autosave"
err=$(cd "$work" && "$edit" rec.sphere-mesh --headless 2>&1); rc=$?
[ $rc -eq 0 ] && echo "$err" | grep -q "unsaved edits" && ok "autosave noted" || bad "autosave note (exit $rc: $err)"
(cd "$work" && "$edit" rec.sphere-mesh --headless --recover --output recovered.sphere-mesh >/dev/null 2>&1)
[ "$(sed -n 3p "$work/recovered.sphere-mesh" | awk '{print $1}')" = "3" ] && ok "--recover loads the autosave" || bad "--recover"
(cd "$work" && "$edit" rec.sphere-mesh --headless --discard-autosave >/dev/null 2>&1)
[ ! -e "$work/rec.sphere-mesh.autosave" ] && ok "--discard-autosave deletes it" || bad "--discard-autosave"
expect_fail "--recover with nothing to recover" "no unsaved edits" rec.sphere-mesh --headless --recover

if [ -x "$cli" ]; then
  out=$("$cli" edit --help 2>&1); [ $? -eq 0 ] && echo "$out" | grep -q "spheremesh-edit MODEL" && ok "spheremesh edit" || bad "spheremesh edit: $out"
fi

if [ -z "${DISPLAY:-}" ]; then echo "skip screenshots: no DISPLAY (run under xvfb-run -a)"; exit $fail; fi
shot() {  # name, args...
  local name=$1; shift
  local png="$work/$name.png"
  rm -f "$png"
  (cd "$work" && "$edit" fig.sphere-mesh --mesh box.obj --samples 2000 "$@" --headless --screenshot "$png" --width 480 --height 320) >"$work/$name.log" 2>&1
  local rc=$?
  if [ $rc -ne 0 ] && grep -q "cannot open a window\|GL 3.3" "$work/$name.log"; then echo "skip screenshot $name: no GL"; return; fi
  if [ $rc -eq 0 ] && [ "$(head -c 8 "$png" | od -An -tx1 | tr -d ' ')" = "89504e470d0a1a0a" ] &&
     [ "$(od -An -tu1 -j16 -N8 "$png" | awk '{print $3*256+$4, $7*256+$8}')" = "480 320" ]; then
    ok "screenshot $name"
  else
    bad "screenshot $name: $(tail -1 "$work/$name.log")"
  fi
}
shot panel --select 0,1
shot structure --structure 1 --no-panel
shot ortho --ortho --script all.txt
shot distance --color-distance --opacity 0.8
shot help --help-overlay
exit $fail
