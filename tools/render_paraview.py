#!/usr/bin/env pvpython
"""Render one snapshot of a dem run with ParaView, off screen, to a PNG.

Usage:
    pvpython tools/render_paraview.py RUN_DIR OUT.png [--snapshot K] [--size WxH]

RUN_DIR is a `dem run --out` directory: it reads RUN_DIR/particles.xdmf (the XDMF 3 temporal
collection written by src/output/snapshot_writer.cpp) with ParaView's XDMF 3 reader and draws
every particle as a sphere of its own radius (Glyph filter, sphere glyph scaled by the `radius`
array with scale factor 2, so the glyph diameter is 2 r; no orientation), coloured by `species`
(categorical colours, legend with the species names of the scene). A tumbler gets the drum outline
(circle of radius tumbler.diameter/2 about the z axis through x = y = 0, src/setup_scene.cpp) and a
camera looking down the drum axis (-z, parallel projection); any other kind gets a box outline
(box.lo/box.hi of a box scene when given, else the bounding box of the spheres) and an oblique
view. The title gives the scene kind, the time and the snapshot.

  --snapshot K   snapshot index, 0 .. N-1; negative counts from the end (default -1: the last)
  --size WxH     image size in pixels (default 1200x900)

The scene is the root attribute "scene" of RUN_DIR/particles.h5 (read with h5py when pvpython has
it; Debian's python3-h5py does), else RUN_DIR/scene.toml, else the scene file named in
RUN_DIR/summary.json (without the run's --set overrides; a warning says so).

Off screen: Debian's ParaView 5.11 renders through X (vtkXOpenGLRenderWindow, no EGL or OSMesa),
so `--force-offscreen-rendering` alone aborts without a display. When DISPLAY is unset and the
build needs X, this script starts its own Xvfb (package xvfb) on a free display (-displayfd) for
the render and stops it at exit; other builds (EGL, OSMesa) run as they are. Exit status: 0 on
success, 2 on a usage or input error, 3 when no display can be had, 4 when ParaView wrote no image.
See docs/paraview.md.
"""
import argparse
import atexit
import json
import math
import os
import re
import select
import shutil
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

PROG = "render_paraview.py"

# Categorical colours (Tableau 10), species 0, 1, 2, ...
PALETTE = [
    (0.839, 0.153, 0.157),  # red
    (0.122, 0.467, 0.706),  # blue
    (0.173, 0.627, 0.173),  # green
    (1.000, 0.498, 0.055),  # orange
    (0.580, 0.404, 0.741),  # purple
    (0.549, 0.337, 0.294),  # brown
    (0.890, 0.467, 0.761),  # pink
    (0.498, 0.498, 0.498),  # grey
    (0.737, 0.741, 0.133),  # olive
    (0.090, 0.745, 0.812),  # cyan
]


def fail(msg, code=2):
    sys.stderr.write("%s: error: %s\n" % (PROG, msg))
    sys.exit(code)


def warn(msg):
    sys.stderr.write("%s: warning: %s\n" % (PROG, msg))


def parse_args(argv):
    p = argparse.ArgumentParser(prog=PROG, description="Render a dem run (particles.xdmf) with ParaView to a PNG.")
    p.add_argument("run_dir", help="output directory of `dem run` (holds particles.xdmf)")
    p.add_argument("out_png", help="PNG file to write")
    p.add_argument("--snapshot", type=int, default=-1,
                   help="snapshot index 0..N-1, negative from the end (default -1: the last)")
    p.add_argument("--size", default="1200x900", help="image size WxH in pixels (default 1200x900)")
    a = p.parse_args(argv)
    m = re.fullmatch(r"\s*(\d+)\s*[xX]\s*(\d+)\s*", a.size)
    if not m:
        fail("--size %r: expected WxH, e.g. 1200x900" % a.size)
    a.width, a.height = int(m.group(1)), int(m.group(2))
    if not (16 <= a.width <= 8192 and 16 <= a.height <= 8192):
        fail("--size %s: width and height must be in [16, 8192]" % a.size)
    if not a.out_png.lower().endswith(".png"):
        fail("output %r: the file name must end in .png" % a.out_png)
    return a


def read_snapshots(xdmf):
    """[(time, grid name, [hdf5 files it references])] of the temporal collection, in order."""
    try:
        root = ET.parse(xdmf).getroot()
    except (ET.ParseError, OSError) as e:
        fail("%s: not a readable XDMF file: %s" % (xdmf, e))
    coll = None
    for g in root.iter("Grid"):
        if g.get("GridType") == "Collection":
            coll = g
            break
    grids = list(coll.findall("Grid")) if coll is not None else [g for g in root.iter("Grid")]
    out = []
    for g in grids:
        t = g.find("Time")
        try:
            t_snap = float(t.get("Value")) if t is not None else float(len(out))
        except (TypeError, ValueError):
            t_snap = float(len(out))
        files = sorted({(d.text or "").strip().split(":")[0] for d in g.iter("DataItem")
                        if d.get("Format") == "HDF" and d.text})
        out.append((t_snap, g.get("Name", ""), files))
    return out


def parse_toml(text):
    """The scene TOML as a dict: tomllib (Python >= 3.11), else the toml module, else a minimal
    reader of the keys this script uses (top-level keys, [table] keys, [[species]] names)."""
    try:
        import tomllib
        return tomllib.loads(text)
    except ImportError:
        pass
    except Exception as e:  # noqa: BLE001 - a malformed scene only loses the outline
        warn("scene TOML not parsed (%s); falling back to a minimal reader" % e)
    try:
        import toml
        return toml.loads(text)
    except Exception:  # noqa: BLE001
        pass
    doc, cur = {}, None
    for line in text.splitlines():
        line = re.sub(r"#.*$", "", line).strip()  # scene strings hold no '#'
        if not line:
            continue
        m = re.fullmatch(r"\[\[\s*([\w.]+)\s*\]\]", line)
        if m:
            cur = {}
            doc.setdefault(m.group(1), []).append(cur)
            continue
        m = re.fullmatch(r"\[\s*([\w.]+)\s*\]", line)
        if m:
            cur = doc.setdefault(m.group(1), {})
            continue
        m = re.fullmatch(r"([\w]+)\s*=\s*(.+)", line)
        if m:
            v = m.group(2).strip()
            if v.startswith('"') and v.endswith('"'):
                v = v[1:-1]
            else:
                try:
                    v = float(v)
                except ValueError:
                    pass
            (doc if cur is None else cur)[m.group(1)] = v
    return doc


def read_scene(run_dir):
    """The scene as a dict, or None."""
    index = os.path.join(run_dir, "particles.h5")
    if os.path.isfile(index):
        try:
            import h5py
            with h5py.File(index, "r") as f:
                s = f.attrs.get("scene")
            if s is not None:
                if isinstance(s, bytes):
                    s = s.decode("utf-8")
                return parse_toml(str(s))
        except ImportError:
            pass
        except Exception as e:  # noqa: BLE001
            warn("could not read the scene from %s (%s)" % (index, e))
    stored = os.path.join(run_dir, "scene.toml")
    if os.path.isfile(stored):
        with open(stored, encoding="utf-8") as f:
            return parse_toml(f.read())
    summary = os.path.join(run_dir, "summary.json")
    if os.path.isfile(summary):
        try:
            with open(summary, encoding="utf-8") as f:
                js = json.load(f)
        except (OSError, ValueError):
            js = {}
        path = js.get("scene") if isinstance(js.get("scene"), str) else None
        # relative to the directory dem was run from: try the current one, the run's parent and the
        # repository root (this script lives in tools/)
        repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
        cands = [path, os.path.join(os.path.dirname(os.path.abspath(run_dir)), path), os.path.join(repo, path)] if path else []
        for c in cands:
            if c and os.path.isfile(c):
                warn("scene taken from %s (named in summary.json): --set overrides of the run are not in it" % c)
                with open(c, encoding="utf-8") as f:
                    return parse_toml(f.read())
        if isinstance(js.get("kind"), str):
            return {"kind": js["kind"]}
    return None


def _die_with_parent():
    """In the Xvfb child: get SIGTERM when this script dies, even by a signal (no atexit then)."""
    try:
        import ctypes
        import signal
        ctypes.CDLL(None, use_errno=True).prctl(1, int(signal.SIGTERM), 0, 0, 0)  # PR_SET_PDEATHSIG
    except Exception:  # noqa: BLE001 - not Linux: atexit still stops it on a normal exit
        pass


def ensure_display(width, height):
    """Start a private Xvfb when this ParaView renders through X and there is no display.

    Xvfb picks a free display number itself (-displayfd), so concurrent renders on one machine do
    not race for a number the way `xvfb-run -a` can. The server is stopped when the script exits."""
    if os.environ.get("DISPLAY"):
        return
    try:
        import vtkmodules.vtkRenderingOpenGL2  # noqa: F401 - registers the render window factory
        from vtkmodules.vtkRenderingCore import vtkRenderWindow
        cls = vtkRenderWindow().GetClassName()
    except Exception:  # noqa: BLE001
        cls = "unknown"
    if cls != "vtkXOpenGLRenderWindow":
        return  # EGL / OSMesa / other: off screen without X
    xvfb = shutil.which("Xvfb")
    if not xvfb:
        fail("no X display (DISPLAY is unset) and this ParaView build renders through X; install xvfb "
             "(Debian package xvfb) or run "
             "`xvfb-run -a -s '-screen 0 1280x1024x24 -noreset' pvpython %s ...`" % PROG, code=3)
    rfd, wfd = os.pipe()
    log = tempfile.TemporaryFile()
    screen = "%dx%dx24" % (max(width, 1280) + 64, max(height, 1024) + 64)
    try:
        # -noreset: without it the server resets when its last client leaves, and ParaView's display
        # test (open, close) followed at once by the render window's XOpenDisplay then hits the
        # reset and aborts ("bad X server connection"), now and then, more often on a loaded machine
        proc = subprocess.Popen([xvfb, "-displayfd", str(wfd), "-screen", "0", screen, "-nolisten", "tcp",
                                 "-noreset"], pass_fds=(wfd,), stdin=subprocess.DEVNULL, stdout=log,
                                stderr=log, preexec_fn=_die_with_parent)
    except OSError as e:
        fail("cannot start %s: %s" % (xvfb, e), code=3)
    os.close(wfd)
    got, deadline = b"", time.time() + 30
    while not got.endswith(b"\n") and time.time() < deadline and proc.poll() is None:
        ready, _, _ = select.select([rfd], [], [], 0.5)
        if ready:
            chunk = os.read(rfd, 64)
            if not chunk:
                break
            got += chunk
    os.close(rfd)
    if not got.strip().isdigit():
        proc.kill()
        proc.wait()
        log.seek(0)
        tail = log.read().decode("utf-8", "replace").strip().splitlines()[-3:]
        fail("Xvfb did not start (no display number within 30 s)%s" % (": " + " | ".join(tail) if tail else ""),
             code=3)

    def stop():
        if proc.poll() is None:
            proc.terminate()
            try:
                proc.wait(10)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()

    atexit.register(stop)
    os.environ["DISPLAY"] = ":" + got.strip().decode()


def main(argv):
    a = parse_args(argv)
    run_dir = a.run_dir
    if not os.path.isdir(run_dir):
        fail("run directory %r does not exist (or is not a directory)" % run_dir)
    xdmf = os.path.join(run_dir, "particles.xdmf")
    if not os.path.isfile(xdmf):
        fail("%s not found: is %r the --out directory of a finished `dem run`?" % (xdmf, run_dir))
    snaps = read_snapshots(xdmf)
    n = len(snaps)
    if n == 0:
        fail("%s lists no snapshots" % xdmf)
    k = a.snapshot
    if not -n <= k < n:
        fail("snapshot %d out of range: %s has %d snapshot%s (0..%d, or -1..-%d from the end)"
             % (k, xdmf, n, "" if n == 1 else "s", n - 1, n))
    if k < 0:
        k += n
    t_snap, name, files = snaps[k]
    for f in files:
        if not os.path.isfile(os.path.join(run_dir, f)):
            fail("snapshot %d (%s): data file %s is missing" % (k, name, os.path.join(run_dir, f)))
    out_dir = os.path.dirname(os.path.abspath(a.out_png))
    if not os.path.isdir(out_dir):
        fail("output directory %r does not exist" % out_dir)
    ensure_display(a.width, a.height)
    scene = read_scene(run_dir)
    if scene is None:
        warn("no scene found (particles.h5 attribute, scene.toml, summary.json): drawing a bounding box")
        scene = {}
    render(a, xdmf, k, n, t_snap, scene)


def render(a, xdmf, k, n, t_snap, scene):
    import paraview.simple as pv

    kind = scene.get("kind", "")
    tumbler = scene.get("tumbler") if isinstance(scene.get("tumbler"), dict) else {}
    species = scene.get("species") if isinstance(scene.get("species"), list) else []
    R = None
    if kind == "tumbler":
        try:
            R = 0.5 * float(tumbler["diameter"])
        except (KeyError, TypeError, ValueError):
            warn("tumbler scene without tumbler.diameter: drawing a bounding box instead of the drum")

    def font(pt):  # font sizes are in pixels: scale them with the image (1200x900 reference)
        return max(11, int(round(pt * min(a.width / 1200.0, a.height / 900.0))))

    view = pv.CreateRenderView()
    view.ViewSize = [a.width, a.height]
    view.OrientationAxesVisibility = 0
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    view.Background = [1.0, 1.0, 1.0]

    reader = pv.Xdmf3ReaderS(registrationName="particles", FileName=[os.path.abspath(xdmf)])
    reader.PointArrays = ["radius", "species"]
    times = list(reader.TimestepValues) if reader.TimestepValues else []
    if isinstance(reader.TimestepValues, float):
        times = [reader.TimestepValues]
    t = times[k] if k < len(times) else t_snap
    view.ViewTime = t
    reader.UpdatePipeline(t)
    info = reader.GetDataInformation()
    npart = info.GetNumberOfPoints()
    if npart == 0:
        fail("snapshot %d has no particles" % k)
    bounds = info.GetBounds()

    glyph = pv.Glyph(registrationName="spheres", Input=reader, GlyphType="Sphere")
    glyph.ScaleArray = ["POINTS", "radius"]
    glyph.ScaleFactor = 2.0  # the sphere glyph has radius 0.5: diameter 1 x 2 r
    glyph.OrientationArray = ["POINTS", "No orientation array"]
    glyph.GlyphMode = "All Points"
    res = 32 if npart <= 1000 else 16 if npart <= 50000 else 8
    glyph.GlyphType.ThetaResolution = res
    glyph.GlyphType.PhiResolution = max(6, res * 3 // 4)

    disp = pv.Show(glyph, view)
    pv.ColorBy(disp, ("POINTS", "species"))
    lut = pv.GetColorTransferFunction("species")
    lut.InterpretValuesAsCategories = 1
    rng = reader.PointData["species"].GetRange() if "species" in reader.PointData.keys() else (0, 0)
    nspec = max(len(species), int(rng[1]) + 1)
    ann, cols = [], []
    for i in range(nspec):
        nm = species[i].get("name") if i < len(species) and isinstance(species[i], dict) else None
        ann += [str(i), "%d: %s" % (i, nm) if nm else str(i)]
        cols += list(PALETTE[i % len(PALETTE)])
    lut.Annotations = ann
    lut.IndexedColors = cols
    disp.SetScalarBarVisibility(view, True)
    bar = pv.GetScalarBar(lut, view)
    bar.Title = "species"
    bar.ComponentTitle = ""
    bar.TitleColor = [0, 0, 0]
    bar.LabelColor = [0, 0, 0]
    bar.TitleFontSize = font(18)
    bar.LabelFontSize = font(16)
    bar.WindowLocation = "Upper Right Corner"
    bar.ScalarBarLength = min(0.5, 0.05 + 0.07 * nspec)
    disp.Specular = 0.3
    # paraview.simple resets the camera on the first Render: have it now, then place the camera
    pv.Render(view)

    if R is not None:
        depth = float(tumbler.get("depth", 0.0) or 0.0)
        zf = max(bounds[5], depth) + 0.05 * R  # in front of the particles (camera on +z)
        m = 180
        pts = []
        for i in range(m):
            th = 2 * math.pi * (i + 0.5) / m  # no vertex on the pixel rows through the centre
            pts += [R * math.cos(th), R * math.sin(th), zf]
        drum = pv.PolyLineSource(registrationName="drum", Points=pts, Closed=1)
        dd = pv.Show(drum, view)
        dd.AmbientColor = dd.DiffuseColor = [0.1, 0.1, 0.1]
        dd.LineWidth = 3.0
        dd.RenderLinesAsTubes = 1  # no gaps at the joints of wide lines
        cz = 0.5 * (bounds[4] + bounds[5])
        view.CameraParallelProjection = 1
        view.CameraFocalPoint = [0.0, 0.0, cz]
        view.CameraPosition = [0.0, 0.0, cz + 10 * R]
        view.CameraViewUp = [0.0, 1.0, 0.0]
        aspect = float(a.width) / a.height
        view.CameraParallelScale = 1.15 * R * max(1.0, 1.0 / aspect)
    else:
        bx = scene.get("box") if isinstance(scene.get("box"), dict) else {}
        lo, hi = bx.get("lo"), bx.get("hi")
        if (kind == "box" and isinstance(lo, list) and isinstance(hi, list) and len(lo) == 3 and len(hi) == 3):
            box = pv.Box(registrationName="bounds", XLength=hi[0] - lo[0], YLength=hi[1] - lo[1],
                         ZLength=hi[2] - lo[2], Center=[0.5 * (lo[i] + hi[i]) for i in range(3)])
            bd = pv.Show(box, view)
            bd.SetRepresentationType("Outline")
        else:  # the bounding box of the spheres (not of their centres)
            box = pv.Outline(registrationName="bounds", Input=glyph)
            bd = pv.Show(box, view)
        bd.AmbientColor = bd.DiffuseColor = [0.1, 0.1, 0.1]
        bd.LineWidth = 2.0
        bd.RenderLinesAsTubes = 1
        # oblique view (y up) at a distance that fits the spheres' bounding sphere into the 30 degree
        # view angle with a margin for the title and the legend
        rmax = reader.PointData["radius"].GetRange()[1] if "radius" in reader.PointData.keys() else 0.0
        c = [0.5 * (bounds[2 * i] + bounds[2 * i + 1]) for i in range(3)]
        rb = 0.5 * math.sqrt(sum((bounds[2 * i + 1] - bounds[2 * i] + 2 * rmax) ** 2 for i in range(3)))
        rb = max(rb, 1e-12)
        aspect = float(a.width) / a.height
        dist = 1.2 * rb / math.sin(math.radians(15.0)) * max(1.0, 1.0 / aspect)
        d = [1.0, 0.7, 1.6]
        nd = math.sqrt(sum(x * x for x in d))
        view.CameraFocalPoint = c
        view.CameraPosition = [c[i] + dist * d[i] / nd for i in range(3)]
        view.CameraViewUp = [0.0, 1.0, 0.0]
        view.CameraViewAngle = 30.0

    title = "%s   t = %.4g s   snapshot %d (of 0..%d)   %d particles" % (kind or "dem run", t, k, n - 1, npart)
    text = pv.Text(registrationName="title", Text=title)
    td = pv.Show(text, view)
    td.WindowLocation = "Upper Center"
    td.FontSize = font(22)
    td.Color = [0, 0, 0]

    pv.Render(view)
    pv.SaveScreenshot(a.out_png, view, ImageResolution=[a.width, a.height], TransparentBackground=0)
    if not os.path.isfile(a.out_png):
        fail("ParaView wrote no %s" % a.out_png, code=4)
    print("%s: wrote %s (%dx%d, snapshot %d of 0..%d, t = %.6g s)" % (PROG, a.out_png, a.width, a.height, k, n - 1, t))


if __name__ == "__main__":
    main(sys.argv[1:])
