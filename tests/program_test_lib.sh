# Shared by the GL program tests (tests/viewer/screenshot_test.sh, tests/editor/edit_test.sh):
# the pass/fail reporting and the small figure sphere-mesh both draw. Source it; `fail` ends 1
# once any check failed.
fail=0
ok() { echo "ok   $*"; }
bad() { echo "FAIL $*"; fail=1; }

# Writes to $1 a sphere-mesh of five spheres, a triangle and two segments.
write_figure() {
  cat > "$1" <<'SM'
Sphere Mesh 2.0
Duration: 0 seconds
5 1 2
====================
0 0 0 0.35
1.2 0.1 0 0.3
0.5 1.0 0.1 0.25
-0.9 1.2 0 0.12
2.0 -0.5 0.2 0.1
0 1 2
2 3
1 4
SM
}
