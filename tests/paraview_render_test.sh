#!/usr/bin/env bash
# ParaView check of the XDMF output (issue 15): run a very short tumbler, render its last snapshot
# with tools/render_paraview.py under pvpython (off screen) and check the PNG: it exists, has the
# requested size and is not blank (several distinct colours, both species' colours present).
#
# Usage: tests/paraview_render_test.sh DEM_BINARY WORK_DIR
# Exit: 0 pass, 1 fail, 77 skipped (no pvpython: Debian package python3-paraview).
set -u

if [ $# -ne 2 ]; then
  echo "usage: $0 DEM_BINARY WORK_DIR" >&2
  exit 2
fi
DEM=$1
WORK=$2
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/.." && pwd)
SCRIPT=$ROOT/tools/render_paraview.py

if ! command -v pvpython > /dev/null 2>&1; then
  echo "SKIPPED: pvpython not installed (Debian package python3-paraview)"
  exit 77
fi
if [ ! -x "$DEM" ]; then
  echo "FAIL: dem binary '$DEM' not found or not executable" >&2
  exit 1
fi

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

mkdir -p "$WORK" || fail "cannot create $WORK"
RUN=$WORK/run
PNG=$WORK/tumbler.png
W=640
H=480
rm -f "$PNG"

start=$(date +%s)
"$DEM" run --quiet "$ROOT/scenes/tumbler.toml" --out "$RUN" --force \
  --set tumbler.revolutions=0.002 --threads 1 || fail "dem run failed (exit $?)"
[ -f "$RUN/particles.xdmf" ] || fail "the run wrote no $RUN/particles.xdmf"

# Error paths: clear message, non-zero exit, no PNG.
out=$(pvpython "$SCRIPT" "$WORK/no_such_run" "$PNG" 2>&1) && fail "a missing run directory was accepted"
echo "$out" | grep -q "does not exist" || fail "missing run directory: unexpected message: $out"
out=$(pvpython "$SCRIPT" "$RUN" "$PNG" --snapshot 99 2>&1) && fail "snapshot 99 was accepted"
echo "$out" | grep -q "out of range" || fail "snapshot out of range: unexpected message: $out"
[ ! -e "$PNG" ] || fail "a failed render left $PNG"

# The render (the script re-runs itself under xvfb-run when there is no X display).
pvpython "$SCRIPT" "$RUN" "$PNG" --size ${W}x${H} || fail "render_paraview.py failed (exit $?)"
[ -s "$PNG" ] || fail "no PNG written at $PNG"

# Check the image with ParaView's own VTK (vtkPNGReader): size, distinct colours, species colours.
pvpython - "$PNG" "$W" "$H" <<'EOF' || fail "PNG check failed"
import sys
from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.util.numpy_support import vtk_to_numpy
path, w, h = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
r = vtkPNGReader()
if not r.CanReadFile(path):
    sys.exit("not a PNG: %s" % path)
r.SetFileName(path)
r.Update()
img = r.GetOutput()
dims = img.GetDimensions()
if (dims[0], dims[1]) != (w, h):
    sys.exit("size %dx%d, expected %dx%d" % (dims[0], dims[1], w, h))
px = vtk_to_numpy(img.GetPointData().GetScalars())[:, :3].astype(int)
colours = {tuple(p) for p in px[:: max(1, len(px) // 20000)]}
if len(colours) < 20:
    sys.exit("blank-looking image: only %d distinct colours" % len(colours))
white = (px.min(axis=1) >= 250).mean()
if white > 0.97:
    sys.exit("blank-looking image: %.1f %% white" % (100 * white))
# species 0 is drawn red (R >> G, B), species 1 blue (B >> R): both must cover part of the image
red = ((px[:, 0] > px[:, 1] + 60) & (px[:, 0] > px[:, 2] + 60)).mean()
blue = ((px[:, 2] > px[:, 0] + 60) & (px[:, 2] > px[:, 1] + 20)).mean()
if red < 0.01 or blue < 0.01:
    sys.exit("species colours missing: red %.3f, blue %.3f of the pixels" % (red, blue))
print("PNG %dx%d: %d distinct colours, %.0f %% white, red %.2f, blue %.2f"
      % (w, h, len(colours), 100 * white, red, blue))
EOF

echo "PASS: paraview render in $(( $(date +%s) - start )) s ($PNG)"
