#!/usr/bin/env bash
# The issue-8 session on the seed paper's foot, headless: the builder's automatic result (64
# spheres), then an editing script down to the paper's tweaked resolution (14 spheres), with
# the figures before and after. A regression guard on counts and distances, not the paper's
# numbers (see the report in issue 8):
#   tests/editor/foot_session.sh BUILD_DIR SOURCE_DIR WORK_DIR
# Skips (77) when ../shared/meshes/foot.obj is not there.
set -u
build=${1:?build dir}; src=${2:?source dir}; work=${3:?work dir}
mkdir -p "$work"
build=$(cd "$build" && pwd); work=$(cd "$work" && pwd); src=$(cd "$src" && pwd)
foot="$src/../shared/meshes/foot.obj"
[ -f "$foot" ] || { echo "skip: $foot not found"; exit 77; }
"$build/builder/spheremesh" build "$foot" -o "$work/foot64.sphere-mesh" --spheres 64 >/dev/null || exit 1
cat > "$work/foot_session.txt" <<'TXT'
# From the builder's automatic foot (64 spheres) to the paper's tweaked resolution (14)
print
assess
auto 40
assess
auto 10
expect spheres 14
assess
expect a2b 5 b2a 5
save foot14.sphere-mesh
undo 2
expect spheres 64
TXT
cd "$work" && "$build/builder/spheremesh-edit" foot64.sphere-mesh --mesh "$foot" --script foot_session.txt --headless
