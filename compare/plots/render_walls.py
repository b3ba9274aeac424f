#!/usr/bin/python3
"""Pictures of the deformed walls, rendered off-screen with VTK (python3-vtk9).

Usage: /usr/bin/python3 compare/plots/render_walls.py PATH...
PATH: a case folder or a results folder (every case folder below it). Per folder:

- tube and sheet cases with a DPD surface series (vtk/surface.pvd) and an FE series
  (fe/fe.pvd): walls.png, the DPD wall (its matrix triangles) and the FE wall at the last load,
  side by side, coloured by one stress on one scale: tubes the hoop Cauchy stress
  sigma_tt = e_t . sigma e_t (the FE's through-thickness mean (1/h) int sigma_tt dr, the value a
  membrane carries), sheets the largest in-plane principal Cauchy stress (kPa). The FE is its
  mid-surface (the reference mid-radius / mid-plane cut through the solid, moved by the
  displacement), mirrored from the modelled quarter ring / eighth sheet; a tube's FE segment is
  repeated along the axis to the DPD length (its solution is uniform along z). With only one of
  the two series, that one alone.
- peel cases (snapshots/seed*/surface.pvd): peel_surface.png, the strip at every snapshot seen
  along the peel front, the two layers coloured by the largest in-plane principal stress.

Without a display (no DISPLAY) the script runs itself under xvfb-run (Debian's xvfb). Prints the
PNG paths it wrote, one per line, and the render time of each on stderr. Without VTK for Python
or without a display and xvfb-run it renders nothing: one line "render_walls: no pictures: ..."
naming the package to install on stderr, exit status 3.
"""

import importlib
import math
import os
import shutil
import sys
import time
import xml.etree.ElementTree as ET

NOT_RENDERED = 3  # exit status: nothing rendered, a package is missing


def no_pictures(why):
    print(f"render_walls: no pictures: {why}", file=sys.stderr)
    sys.exit(NOT_RENDERED)


for module, package in (("numpy", "python3-numpy"), ("vtkmodules.vtkRenderingOpenGL2",
                                                     "python3-vtk9")):
    try:
        importlib.import_module(module)
    except ImportError as e:
        no_pictures(f"{module} cannot be imported by {sys.executable}: {e} "
                    f"(apt-get install {package})")

import numpy as np  # noqa: E402


def relaunch_with_display(argv):
    # Mesa's llvmpipe rasterizes on several threads and then the same scene differs in a few
    # pixels from run to run; on one thread every picture is the same, byte for byte.
    os.environ.setdefault("LP_NUM_THREADS", "1")
    if os.environ.get("DISPLAY") or os.environ.get("MESOWALL_NO_XVFB"):
        return
    xvfb = shutil.which("xvfb-run")
    if not xvfb:
        no_pictures("no DISPLAY and no xvfb-run (apt-get install xvfb)")
    os.environ["MESOWALL_NO_XVFB"] = "1"  # no second relaunch
    os.execv(xvfb, [xvfb, "-a", "-s", "-screen 0 1920x1080x24", sys.executable,
                    os.path.abspath(__file__)] + argv[1:])


from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy  # noqa: E402
from vtkmodules.vtkCommonCore import vtkLookupTable  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkCylinder, vtkPlane  # noqa: E402
from vtkmodules.vtkCommonTransforms import vtkTransform  # noqa: E402
from vtkmodules.vtkFiltersCore import (  # noqa: E402
    vtkAppendPolyData, vtkCutter, vtkPolyDataNormals)
from vtkmodules.vtkFiltersGeneral import (  # noqa: E402
    vtkTransformPolyDataFilter, vtkWarpVector)
from vtkmodules.vtkFiltersGeometry import vtkGeometryFilter  # noqa: E402
from vtkmodules.vtkFiltersSources import vtkPlaneSource  # noqa: E402,F401
from vtkmodules.vtkIOImage import vtkPNGWriter  # noqa: E402
from vtkmodules.vtkIOXML import (  # noqa: E402
    vtkXMLMultiBlockDataReader, vtkXMLPolyDataReader, vtkXMLPUnstructuredGridReader,
    vtkXMLUnstructuredGridReader)
from vtkmodules.vtkFiltersGeneral import vtkReflectionFilter  # noqa: E402
from vtkmodules.vtkRenderingAnnotation import vtkScalarBarActor  # noqa: E402
from vtkmodules.vtkRenderingCore import (  # noqa: E402
    vtkActor, vtkPolyDataMapper, vtkRenderer, vtkRenderWindow, vtkTextActor,
    vtkWindowToImageFilter)
import vtkmodules.vtkRenderingOpenGL2  # noqa: E402,F401
import vtkmodules.vtkRenderingFreeType  # noqa: E402,F401

READERS = {".vtp": vtkXMLPolyDataReader, ".vtu": vtkXMLUnstructuredGridReader,
           ".pvtu": vtkXMLPUnstructuredGridReader, ".vtm": vtkXMLMultiBlockDataReader}


def pvd_entries(path):
    """(time, absolute file) of a .pvd collection, in file order."""
    root = ET.parse(path).getroot()
    base = os.path.dirname(path)
    return [(float(d.get("timestep")), os.path.join(base, d.get("file")))
            for d in root.find("Collection").findall("DataSet")]


def read(path):
    r = READERS[os.path.splitext(path)[1]]()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


def cell_array(data, name):
    a = data.GetCellData().GetArray(name)
    return None if a is None else vtk_to_numpy(a).astype(float)


def point_array(data, name):
    a = data.GetPointData().GetArray(name)
    return None if a is None else vtk_to_numpy(a).astype(float)


def shown_values(data):
    v = cell_array(data, "shown")
    return v if v is not None else point_array(data, "shown")


def set_point_scalar(data, name, values):
    arr = numpy_to_vtk(np.ascontiguousarray(values, dtype=float), deep=1)
    arr.SetName(name)
    data.GetPointData().AddArray(arr)
    data.GetPointData().SetActiveScalars(name)


def set_cell_scalar(data, name, values):
    arr = numpy_to_vtk(np.ascontiguousarray(values, dtype=float), deep=1)
    arr.SetName(name)
    data.GetCellData().AddArray(arr)
    data.GetCellData().SetActiveScalars(name)


def principal_in_plane(sxx, syy, sxy):
    return 0.5 * (sxx + syy) + np.sqrt(0.25 * (sxx - syy) ** 2 + sxy ** 2)


def polydata(algorithm_output_or_data):
    g = vtkGeometryFilter()
    g.SetInputData(algorithm_output_or_data)
    g.Update()
    out = g.GetOutput()
    return out


def transformed(data, transform):
    f = vtkTransformPolyDataFilter()
    f.SetInputData(data)
    f.SetTransform(transform)
    f.Update()
    return f.GetOutput()


def reflected(data, plane):
    """data and its mirror image about the plane x = 0 (plane "x") or y = 0 ("y")."""
    r = vtkReflectionFilter()
    r.SetInputData(data)
    if plane == "x":
        r.SetPlaneToX()
    else:
        r.SetPlaneToY()
    r.SetCenter(0.0)
    r.CopyInputOn()
    r.Update()
    return polydata(r.GetOutput())


def hoop(sig, pts):
    """e_t . sigma e_t at points (x, y, z) about the z axis, sigma as a dict of components."""
    th = np.arctan2(pts[:, 1], pts[:, 0])
    sn, cs = np.sin(th), np.cos(th)
    return sig["xx"] * sn * sn + sig["yy"] * cs * cs - 2.0 * sig["xy"] * sn * cs


def fe_sigma(data):
    # deal.II writes its cell-wise fields as point data of each cell's patch.
    return {k: point_array(data, "sigma_" + k) for k in ("xx", "yy", "zz", "xy")}


def fe_thickness_mean_hoop(grid):
    """Per patch cell of a tube's FE grid: (reference angle of its centre, through-thickness mean
    hoop stress of its radial column (1/h) sum sigma_tt dr over the current radial extents)."""
    from vtkmodules.util.numpy_support import vtk_to_numpy as v
    X = v(grid.GetPoints().GetData()).astype(float)
    x = X + point_array(grid, "displacement")
    s = hoop(fe_sigma(grid), X)
    cells = grid.GetCells()
    conn = v(cells.GetConnectivityArray())
    off = v(cells.GetOffsetsArray())
    n = len(off) - 1
    th = np.zeros(n)
    value = np.zeros(n)
    dr = np.zeros(n)
    for c in range(n):
        ids = conn[off[c]:off[c + 1]]
        th[c] = np.arctan2(X[ids, 1].mean(), X[ids, 0].mean())
        value[c] = s[ids].mean()
        r = np.hypot(x[ids, 0], x[ids, 1])
        dr[c] = r.max() - r.min()
    key = np.round(th, 6)
    cols = {}
    for k in np.unique(key):
        m = key == k
        cols[k] = float((value[m] * dr[m]).sum() / dr[m].sum())
    angles = np.array(sorted(cols))
    return angles, np.array([cols[a] for a in angles])


def fe_mid_surface(fe_file, tube, quantity):
    """The FE's mid-surface at the last load, deformed, with point scalar `quantity` (kPa):
    tubes the through-thickness mean hoop stress (the membrane value the DPD wall carries),
    sheets the largest in-plane principal stress of the cell layer."""
    grid = read(fe_file)
    pts = vtk_to_numpy(grid.GetPoints().GetData())
    b = grid.GetBounds()
    if tube:
        f = vtkCylinder()
        r = np.hypot(pts[:, 0], pts[:, 1])
        f.SetRadius(0.5 * (r.min() + r.max()))
        f.SetAxis(0.0, 0.0, 1.0)
        f.SetCenter(0.0, 0.0, 0.0)
    else:
        f = vtkPlane()
        f.SetOrigin(0.0, 0.0, b[4] + 0.3 * (b[5] - b[4]))  # inside the one cell layer
        f.SetNormal(0.0, 0.0, 1.0)
    cut = vtkCutter()
    cut.SetInputData(grid)
    cut.SetCutFunction(f)
    cut.Update()
    surf = cut.GetOutput()
    if surf.GetNumberOfCells() == 0:
        return None
    if tube:
        angles, means = fe_thickness_mean_hoop(grid)
        c = vtk_to_numpy(surf.GetPoints().GetData())
        th = np.arctan2(c[:, 1], c[:, 0])
        value = means[np.abs(th[:, None] - angles[None, :]).argmin(axis=1)]
    else:
        sg = fe_sigma(surf)
        value = principal_in_plane(sg["xx"], sg["yy"], sg["xy"])
    set_point_scalar(surf, quantity, value)
    surf.GetPointData().SetActiveVectors("displacement")
    w = vtkWarpVector()
    w.SetInputData(surf)
    w.SetScaleFactor(1.0)
    w.Update()
    out = polydata(w.GetOutput())
    out = reflected(out, "x")
    out = reflected(out, "y")
    return out


def dpd_surface(path, tube, quantity):
    data = read(path)
    if data.IsA("vtkMultiBlockDataSet"):
        app = vtkAppendPolyData()
        for b in range(data.GetNumberOfBlocks()):
            app.AddInputData(data.GetBlock(b))
        app.Update()
        data = app.GetOutput()
    name = "stress_hoop" if tube else "stress_1"
    v = cell_array(data, name)
    if v is None:
        return None
    set_cell_scalar(data, quantity, v)
    return data


def tile_along_z(data, length):
    """Copies of a tube segment side by side along z until they span `length`."""
    b = data.GetBounds()
    seg = b[5] - b[4]
    if seg <= 0:
        return data
    n = max(1, int(round(length / seg)))
    app = vtkAppendPolyData()
    for k in range(n):
        t = vtkTransform()
        t.Translate(0.0, 0.0, k * seg - b[4])
        app.AddInputData(transformed(data, t))
    app.Update()
    return app.GetOutput()


def lookup_table(lo, hi):
    lut = vtkLookupTable()
    lut.SetTableRange(lo, hi)
    lut.SetHueRange(0.667, 0.0)  # blue (low) to red (high)
    lut.SetNumberOfTableValues(256)
    lut.Build()
    return lut


def actor(data, lut, lo, hi, name):
    normals = vtkPolyDataNormals()
    normals.SetInputData(data)
    normals.ComputeCellNormalsOff()
    normals.SplittingOff()
    normals.Update()
    m = vtkPolyDataMapper()
    m.SetInputData(normals.GetOutput())
    if data.GetCellData().GetArray(name) is not None:
        m.SetScalarModeToUseCellFieldData()
    else:
        m.SetScalarModeToUsePointFieldData()
    m.SelectColorArray(name)
    m.SetLookupTable(lut)
    m.SetScalarRange(lo, hi)
    m.ScalarVisibilityOn()
    a = vtkActor()
    a.SetMapper(m)
    a.GetProperty().SetAmbient(0.25)
    a.GetProperty().SetDiffuse(0.8)
    return a


def text(s, x, y, size=18, bold=False):
    t = vtkTextActor()
    t.SetInput(s)
    t.GetTextProperty().SetFontSize(size)
    t.GetTextProperty().SetColor(0.05, 0.05, 0.05)
    t.GetTextProperty().SetBold(bold)
    t.SetPosition(x, y)
    return t


def render(panels, lut, lo, hi, title, bar_title, path, size=(1600, 700), view=None, zoom=0.8):
    """panels: list of (label, polydata); one viewport each, same camera scale."""
    win = vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(*size)
    win.SetMultiSamples(8)
    n = len(panels)
    scale = 0.0
    renderers = []
    for k, (label, data) in enumerate(panels):
        r = vtkRenderer()
        r.SetViewport(k / n, 0.18, (k + 1) / n, 0.84)
        r.SetBackground(1.0, 1.0, 1.0)
        r.AddActor(actor(data, lut, lo, hi, "shown"))
        cam = r.GetActiveCamera()
        cam.ParallelProjectionOn()
        b = data.GetBounds()
        c = [(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2]
        direction, up = view
        cam.SetFocalPoint(*c)
        cam.SetPosition(*(np.array(c) + 100.0 * np.array(direction)))
        cam.SetViewUp(*up)
        r.ResetCamera()
        scale = max(scale, cam.GetParallelScale())
        renderers.append(r)
        win.AddRenderer(r)
        label_r = vtkRenderer()
        label_r.SetViewport(k / n, 0.84, (k + 1) / n, 0.92)
        label_r.SetBackground(1.0, 1.0, 1.0)
        v = shown_values(data)
        med = float(np.median(v))
        med = 0.0 if abs(med) < 1e-9 * max(abs(lo), abs(hi)) else med
        label_r.AddActor2D(text(f"{label}: median {med:.4g}", 20, 8, 18 if n <= 2 else 15,
                                True))
        win.AddRenderer(label_r)
    for r in renderers:  # one scale: equal lengths look equal in every panel
        r.GetActiveCamera().SetParallelScale(zoom * scale)  # ResetCamera leaves a wide margin
    bar_r = vtkRenderer()
    bar_r.SetViewport(0.0, 0.0, 1.0, 0.18)
    bar_r.SetBackground(1.0, 1.0, 1.0)
    bar = vtkScalarBarActor()
    bar.SetLookupTable(lut)
    bar.SetOrientationToHorizontal()
    bar.SetTitle("")
    bar.SetNumberOfLabels(6)
    bar.SetLabelFormat("%.3g")
    bar.GetPositionCoordinate().SetCoordinateSystemToNormalizedViewport()
    bar.SetPosition(0.2, 0.02)
    bar.SetWidth(0.6)
    bar.SetHeight(0.7)
    for tp in (bar.GetTitleTextProperty(), bar.GetLabelTextProperty()):
        tp.SetColor(0.05, 0.05, 0.05)
        tp.ItalicOff()
        tp.ShadowOff()
    bar.GetTitleTextProperty().SetFontSize(18)
    bar.GetLabelTextProperty().SetFontSize(16)
    bar.UnconstrainedFontSizeOn()
    bar_r.AddActor2D(bar)
    bar_text = text(bar_title, 0, 0, 18, True)
    bar_text.GetPositionCoordinate().SetCoordinateSystemToNormalizedViewport()
    bar_text.SetPosition(0.2, 0.76)
    bar_r.AddActor2D(bar_text)
    win.AddRenderer(bar_r)
    title_r = vtkRenderer()
    title_r.SetViewport(0.0, 0.92, 1.0, 1.0)
    title_r.SetBackground(1.0, 1.0, 1.0)
    title_r.AddActor2D(text(title, 20, 10, 20))
    win.AddRenderer(title_r)
    win.Render()
    grab = vtkWindowToImageFilter()
    grab.SetInput(win)
    grab.ReadFrontBufferOff()
    grab.Update()
    w = vtkPNGWriter()
    w.SetFileName(path)
    w.SetInputConnection(grab.GetOutputPort())
    w.Write()
    win.Finalize()
    return path


def robust_range(arrays):
    """1st to 99th percentile of all values, widened to at least 20 % of the largest magnitude
    (a few per cent between two walls then looks like a few per cent)."""
    v = np.concatenate([a[np.isfinite(a)] for a in arrays if a is not None and a.size])
    lo, hi = float(np.percentile(v, 1)), float(np.percentile(v, 99))
    width = max(hi - lo, 0.2 * float(np.abs(v).max()), 1e-12)
    mid = 0.5 * (lo + hi)
    return mid - 0.5 * width, mid + 0.5 * width


def render_case(case_dir):
    surf_pvd = os.path.join(case_dir, "vtk", "surface.pvd")
    fe_pvd = os.path.join(case_dir, "fe", "fe.pvd")
    if not (os.path.isfile(surf_pvd) or os.path.isfile(fe_pvd)):
        return None
    name = os.path.basename(os.path.normpath(case_dir))
    dpd = fe = None
    load = None
    tube = None
    if os.path.isfile(surf_pvd):
        entries = pvd_entries(surf_pvd)
        load, last = entries[-1]
        probe = read(last)
        if probe.IsA("vtkMultiBlockDataSet"):
            probe = probe.GetBlock(0)
        tube = probe.GetCellData().GetArray("stress_hoop") is not None
        dpd = dpd_surface(last, tube, "shown")
    if os.path.isfile(fe_pvd):
        entries = pvd_entries(fe_pvd)
        fe_load, last = entries[-1]
        load = fe_load if load is None else load
        if tube is None:
            pts = vtk_to_numpy(read(last).GetPoints().GetData())
            tube = np.hypot(pts[:, 0], pts[:, 1]).min() > 0.5 * np.abs(pts[:, :2]).max()
        fe = fe_mid_surface(last, tube, "shown")
        if fe is not None and tube and dpd is not None:
            b = dpd.GetBounds()
            fe = tile_along_z(fe, b[5] - b[4])
    panels = []
    if dpd is not None:
        panels.append(("DPD (matrix triangles)", dpd))
    if fe is not None:
        panels.append(("FE (mid-surface; through-thickness mean, segment repeated along z)"
                       if tube else "FE (mid-plane)", fe))
    if not panels:
        return None
    lo, hi = robust_range([shown_values(d) for _, d in panels])
    lut = lookup_table(lo, hi)
    quantity = "hoop Cauchy stress (kPa)" if tube else "largest in-plane principal stress (kPa)"
    unit = "kPa" if tube else "mN"
    title = f"{name}: deformed walls at the last load ({load:g} {unit}), same colour scale"
    view = ((0.0, -1.0, 0.35), (1.0, 0.0, 0.0)) if tube else ((0.0, 0.0, 1.0), (0.0, 1.0, 0.0))
    size = (1800, 620) if tube else (1500, 820)
    return render(panels, lut, lo, hi, title, quantity, os.path.join(case_dir, "walls.png"),
                  size, view)


def render_peel(case_dir):
    snaps = sorted(d for d in (os.path.join(case_dir, "snapshots", s) for s in
                               os.listdir(os.path.join(case_dir, "snapshots")))
                   if os.path.isfile(os.path.join(d, "surface.pvd")))
    if not snaps:
        return None
    entries = pvd_entries(os.path.join(snaps[0], "surface.pvd"))
    frames = []
    for travel, f in entries:
        d = dpd_surface(f, False, "shown")
        if d is not None:
            frames.append((f"grip travel {travel:.2f} mm", d))
    if not frames:
        return None
    lo, hi = robust_range([shown_values(d) for _, d in frames])
    lo = min(lo, 0.0)
    lut = lookup_table(lo, hi)
    name = os.path.basename(os.path.normpath(case_dir))
    title = (f"{name}, {os.path.basename(snaps[0])}: the two layers at each snapshot (oblique "
             "view; the arms are pulled apart in z at y = 0)")
    return render(frames, lut, lo, hi, title, "largest in-plane principal stress (kPa)",
                  os.path.join(case_dir, "peel_surface.png"), (min(420 * len(frames), 3400), 620),
                  ((1.0, -0.8, 0.45), (0.0, 0.0, 1.0)), zoom=0.95)


def case_dirs(path):
    for dirpath, dirnames, _ in sorted(os.walk(path)):
        dirnames[:] = sorted(d for d in dirnames if d not in ("vtk", "fe", "snapshots"))
        if (os.path.isfile(os.path.join(dirpath, "vtk", "surface.pvd"))
                or os.path.isfile(os.path.join(dirpath, "fe", "fe.pvd"))
                or os.path.isdir(os.path.join(dirpath, "snapshots"))):
            yield dirpath


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    relaunch_with_display(argv)
    status = 0
    for p in argv[1:]:
        for d in case_dirs(p):
            t0 = time.time()
            try:
                out = render_peel(d) if os.path.isdir(os.path.join(d, "snapshots")) \
                    else render_case(d)
            except Exception as e:  # one bad folder does not stop the others
                print(f"render_walls: {d}: {e}", file=sys.stderr)
                status = 1
                continue
            if out:
                print(out)
                print(f"render_walls: {out} in {time.time() - t0:.2f} s", file=sys.stderr)
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv))
