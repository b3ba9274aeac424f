#!/usr/bin/python3
"""Loads VTK XML files with VTK's own readers (python3-vtk9, the library ParaView is built on)
and fails on any reader error, empty dataset, missing array or non-finite value.

Usage: /usr/bin/python3 tests/tools/check_vtk.py [--require KIND ...] PATH...
PATH: files (.vtu .vtp .pvtu .vtm .pvd) or folders (every such file below them). A .pvd is
parsed as XML and each dataset it lists must exist and load. Arrays required by file name:
particles_* / bonds_* / surface_* (DPD) and fe_* (FE), see REQUIRED below. --require KIND
(particles, bonds, surface, fe, vtm, pvd, pvtu; repeatable) fails unless at least one file of
that kind was checked. Exit 0 if all is well, 1 otherwise (one line per problem on stderr).
"""

import math
import os
import sys
import xml.etree.ElementTree as ET

from vtkmodules.vtkCommonCore import VTK_STRING, vtkCommand
from vtkmodules.vtkIOXML import (
    vtkXMLMultiBlockDataReader,
    vtkXMLPolyDataReader,
    vtkXMLPUnstructuredGridReader,
    vtkXMLUnstructuredGridReader,
)
from vtkmodules.util.misc import calldata_type

READERS = {
    ".vtu": vtkXMLUnstructuredGridReader,
    ".vtp": vtkXMLPolyDataReader,
    ".pvtu": vtkXMLPUnstructuredGridReader,
    ".vtm": vtkXMLMultiBlockDataReader,
}

# (point arrays, cell arrays) a file must carry, by file-name prefix.
REQUIRED = {
    "particles_": (["thickness", "kind", "layer", "displacement", "force"], []),
    "bonds_": ([], ["kind", "stretch", "force"]),
    "surface_": (["displacement"],
                 ["area_stretch", "thickness", "stretch_1", "stretch_2", "stretch_direction_1",
                  "tension", "stress", "stress_1", "stress_2", "layer"]),
    # deal.II's DataOut writes cell-wise fields as point data of each cell's patch.
    "fe_": (["displacement", "sigma_xx", "sigma_yy", "sigma_zz", "sigma_xy", "sigma_yz",
             "sigma_xz", "J", "fibre_stretch_0", "material_id"], []),
}
# Arrays that may hold NaN by design (bond force where the scene has no such term).
MAY_BE_NAN = {"force"}


class Checker:
    def __init__(self):
        self.problems = []
        self.kinds = set()
        self.n_files = 0
        self.seen = set()

    def fail(self, path, what):
        self.problems.append(f"{path}: {what}")

    def read(self, path):
        ext = os.path.splitext(path)[1]
        reader = READERS[ext]()
        errors = []

        @calldata_type(VTK_STRING)
        def on_error(_obj, _event, message):
            errors.append(" ".join(str(message).split()))

        reader.AddObserver(vtkCommand.ErrorEvent, on_error)
        reader.AddObserver(vtkCommand.WarningEvent, on_error)
        reader.SetFileName(path)
        reader.Update()
        for e in errors:
            self.fail(path, "reader: " + e[:300])
        return reader.GetOutput(), not errors

    def check_arrays(self, path, data, base):
        required = next((r for p, r in REQUIRED.items() if base.startswith(p)), ([], []))
        for where, attrs, names in (("point", data.GetPointData(), required[0]),
                                    ("cell", data.GetCellData(), required[1])):
            for name in names:
                if attrs.GetArray(name) is None:
                    self.fail(path, f"{where} array '{name}' missing")
            n = data.GetNumberOfPoints() if where == "point" else data.GetNumberOfCells()
            for k in range(attrs.GetNumberOfArrays()):
                a = attrs.GetArray(k)
                if a is None:
                    continue
                if a.GetNumberOfTuples() != n:
                    self.fail(path, f"{where} array '{a.GetName()}' has {a.GetNumberOfTuples()} "
                              f"tuples for {n} {where}s")
                if a.GetName() in MAY_BE_NAN and base.startswith("bonds_"):
                    continue
                for c in range(a.GetNumberOfComponents()):
                    lo, hi = a.GetRange(c)
                    if not (math.isfinite(lo) and math.isfinite(hi)):
                        self.fail(path, f"{where} array '{a.GetName()}' is not finite")
                        break

    def check_dataset(self, path):
        key = os.path.realpath(path)
        if key in self.seen:
            return
        self.seen.add(key)
        base = os.path.basename(path)
        ext = os.path.splitext(path)[1]
        data, ok = self.read(path)
        self.n_files += 1
        self.kinds.add(ext[1:])
        for p in REQUIRED:
            if base.startswith(p):
                self.kinds.add(p[:-1])
        if not ok:
            return
        if ext == ".vtm":
            n_blocks = data.GetNumberOfBlocks()
            if n_blocks == 0:
                self.fail(path, "multiblock has no blocks")
            for b in range(n_blocks):
                block = data.GetBlock(b)
                if block is None or block.GetNumberOfCells() == 0:
                    self.fail(path, f"block {b} is empty")
                else:
                    self.check_arrays(f"{path}[block {b}]", block, base)
            return
        if data.GetNumberOfPoints() == 0 or data.GetNumberOfCells() == 0:
            self.fail(path, f"{data.GetNumberOfPoints()} points, {data.GetNumberOfCells()} cells")
            return
        self.check_arrays(path, data, base)
        if base.startswith("surface_"):  # lambda_1 lambda_2 = A / A0 (the file's own fields)
            cd = data.GetCellData()
            l1, l2, j = (cd.GetArray(n) for n in ("stretch_1", "stretch_2", "area_stretch"))
            if l1 is not None and l2 is not None and j is not None:
                for c in range(data.GetNumberOfCells()):
                    a, b, s = l1.GetValue(c), l2.GetValue(c), j.GetValue(c)
                    if a < b or abs(a * b - s) > 1e-6 * s:
                        self.fail(path, f"cell {c}: stretch_1 {a}, stretch_2 {b}, "
                                  f"area_stretch {s}")
                        break

    def check_pvd(self, path):
        self.n_files += 1
        self.kinds.add("pvd")
        try:
            root = ET.parse(path).getroot()
        except ET.ParseError as e:
            self.fail(path, f"not XML: {e}")
            return
        if root.get("type") != "Collection" or root.find("Collection") is None:
            self.fail(path, "not a VTKFile of type Collection")
            return
        sets = root.find("Collection").findall("DataSet")
        if not sets:
            self.fail(path, "collection lists no dataset")
        times = []
        for s in sets:
            f = s.get("file")
            times.append(float(s.get("timestep", "nan")))
            target = os.path.join(os.path.dirname(path), f or "")
            if not f or not os.path.isfile(target):
                self.fail(path, f"dataset file '{f}' does not exist")
            elif os.path.splitext(f)[1] not in READERS:
                self.fail(path, f"dataset '{f}' has no XML reader")
            else:
                self.check_dataset(target)
        if any(not math.isfinite(t) for t in times):
            self.fail(path, "a timestep is not a number")

    def check(self, path):
        ext = os.path.splitext(path)[1]
        if ext == ".pvd":
            self.check_pvd(path)
        elif ext in READERS:
            self.check_dataset(path)


def main(argv):
    required, paths = [], []
    it = iter(argv[1:])
    for a in it:
        if a == "--require":
            required.append(next(it, ""))
        else:
            paths.append(a)
    if not paths:
        print(__doc__, file=sys.stderr)
        return 2
    checker = Checker()
    for p in paths:
        if os.path.isdir(p):
            for dirpath, _, files in sorted(os.walk(p)):
                for f in sorted(files):
                    checker.check(os.path.join(dirpath, f))
        elif os.path.isfile(p):
            checker.check(p)
        else:
            checker.fail(p, "no such file or folder")
    for k in required:
        if k not in checker.kinds:
            checker.fail(",".join(paths), f"no file of kind '{k}' was found")
    for p in checker.problems[:30]:
        print("check_vtk: " + p, file=sys.stderr)
    if len(checker.problems) > 30:
        print(f"check_vtk: ... and {len(checker.problems) - 30} more", file=sys.stderr)
    print(f"check_vtk: {checker.n_files} files, {len(checker.problems)} problems")
    return 1 if checker.problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
