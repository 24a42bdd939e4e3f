#!/usr/bin/env bash
# The main job on a default input, from nothing: installs what is missing, builds, then builds a
# sphere-mesh from Debian's CGAL camel, prints what it made and how good it is, writes it to
# out/, and shows it when a display exists.
#
#   scripts/quickstart.sh [MESH] [extra 'spheremesh build' options]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$here/scripts/setup.sh"

tool="$here/build/builder/spheremesh"
input=${1:-$here/data/meshes/camel.off}
shift || true
[ -f "$input" ] || { echo "quickstart: input mesh '$input' not found" >&2; exit 1; }
mkdir -p "$here/out"
name=$(basename "${input%.*}")
output="$here/out/$name.sphere-mesh"

echo
echo "== spheremesh build $(realpath --relative-to="$PWD" "$input") -o $(realpath --relative-to="$PWD" "$output") --assess $*"
"$tool" build "$input" -o "$output" --assess "$@"
echo
echo "== spheremesh info $(realpath --relative-to="$PWD" "$output")"
"$tool" info "$output"

if [ -n "${DISPLAY:-}" ] && "$tool" --help | grep -q '^  view'; then
  echo
  echo "== spheremesh view (close the window to finish)"
  "$tool" view "$output" --mesh "$input" || echo "quickstart: viewer failed (see above)" >&2
fi
