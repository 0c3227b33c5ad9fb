#!/usr/bin/env python3
"""Reads a run directory's VTK output with VTK's own XML readers and checks it against summary.json.

Usage: vtk_readback.py RUN_DIR

Checks (each failure is listed; the exit status is 1 if any):
- run.pvd parses (xml.etree) and every file it lists exists; its timesteps are in seconds: the last one equals
  t_end (t u_max/H, from summary.json) times H/u_max (from summary.json's parameter rows);
- every .vti/.vtp reads with vtkXMLImageDataReader/vtkXMLPolyDataReader without an error or warning;
- the fluid files have velocity, pressure, density, force_density, vorticity (1 component) and stress
  (9 components), all finite; |u| max is u_max at t = 0 (the flow starts as the Poiseuille profile) and at the
  inlet (its prescribed profile, 1 %) in every snapshot, and below 1.5 u_max everywhere;
- field data: TimeValue equals the .pvd timestep, t_star the time in t u_max/H, and the strings Software, Source
  commit and Config hash equal summary.json's provenance;
- the body files have velocity, force (points) and tension (cells), finite; the number of bodies (distinct
  `body` values) is the same in every snapshot; the first body's perimeter change between the first and the
  last snapshot equals summary.json's delta_p_final (for a cell whose rest shape is its initial shape);
- the bond files: bonded is 0/1, the bonded count of the last snapshot over that of the first equals
  summary.json's n_l_final.
"""

import json
import math
import os
import sys
import xml.etree.ElementTree as ET

from vtkmodules.vtkCommonCore import vtkCommand, vtkOutputWindow  # noqa: F401
from vtkmodules.vtkIOXML import vtkXMLImageDataReader, vtkXMLPolyDataReader
from vtkmodules.util.numpy_support import vtk_to_numpy
import numpy as np

failures = []


def check(cond, msg):
    if not cond:
        failures.append(msg)
    return cond


class ErrorCatcher:
    """Collects VTK error and warning events of a reader."""

    def __init__(self):
        self.messages = []

    def __call__(self, obj, event, calldata=None):
        self.messages.append(f"{event}")


def read(path):
    reader = vtkXMLImageDataReader() if path.endswith(".vti") else vtkXMLPolyDataReader()
    catcher = ErrorCatcher()
    reader.AddObserver(vtkCommand.ErrorEvent, catcher)
    reader.AddObserver(vtkCommand.WarningEvent, catcher)
    reader.SetFileName(path)
    reader.Update()
    check(reader.GetErrorCode() == 0, f"{path}: reader error code {reader.GetErrorCode()}")
    check(not catcher.messages, f"{path}: VTK reported {catcher.messages}")
    return reader.GetOutput()


def field_number(data, name):
    a = data.GetFieldData().GetArray(name)
    return None if a is None else a.GetValue(0)


def field_text(data, name):
    a = data.GetFieldData().GetAbstractArray(name)
    return None if a is None else a.GetValue(0)


def array(attrs, name, components, where):
    a = attrs.GetArray(name)
    if not check(a is not None, f"{where}: array {name} missing"):
        return None
    check(
        a.GetNumberOfComponents() == components,
        f"{where}: {name} has {a.GetNumberOfComponents()} components, expected {components}",
    )
    v = vtk_to_numpy(a)
    check(np.all(np.isfinite(v)), f"{where}: {name} has non-finite values")
    return v


def perimeter(points):
    d = np.roll(points, -1, axis=0) - points
    return float(np.sum(np.hypot(d[:, 0], d[:, 1])))


def main(run):
    summary = json.load(open(os.path.join(run, "summary.json")))
    prov = summary["provenance"]
    rows = summary["parameters"]["rows"]

    def si(symbol):
        for r in rows:
            if r["symbol"] == symbol and r["si"] is not None:
                return r["si"]
        raise KeyError(f"no parameter row with symbol {symbol!r}: {[r['symbol'] for r in rows]}")

    h, u_max = si("H"), si("u_max")
    pvd = ET.parse(os.path.join(run, "run.pvd")).getroot()
    sets = [(float(d.get("timestep")), int(d.get("part")), d.get("file")) for d in pvd.iter("DataSet")]
    check(sets, "run.pvd lists no dataset")
    t_last = max(t for t, _, _ in sets)
    want = summary["t_end"] * h / u_max
    check(abs(t_last - want) <= 1e-6 * want, f"last .pvd timestep {t_last} s, expected t_end H/u_max = {want} s")
    by_part = {}
    for t, part, f in sets:
        by_part.setdefault(part, []).append((t, f))
    counts = {"vti": 0, "vtp": 0}
    body_counts, first_perimeter, last_perimeter, bonded = set(), None, None, []
    for part, entries in sorted(by_part.items()):
        entries.sort()
        for k, (t, f) in enumerate(entries):
            path = os.path.join(run, f)
            if not check(os.path.isfile(path), f"{f} listed in run.pvd is missing"):
                continue
            data = read(path)
            counts["vti" if f.endswith(".vti") else "vtp"] += 1
            tv = field_number(data, "TimeValue")
            check(tv is not None and abs(tv - t) <= 1e-9 * max(t, 1e-30), f"{f}: TimeValue {tv} != .pvd {t}")
            ts = field_number(data, "t_star")
            check(ts is not None and abs(ts * h / u_max - t) <= 1e-6 * max(t, 1e-12), f"{f}: t_star {ts} vs {t} s")
            for key, name in [("code", "Software"), ("config_hash", "Config hash")]:
                check(field_text(data, name) == prov[key], f"{f}: {name} {field_text(data, name)!r} != {prov[key]!r}")
            commit = field_text(data, "Source commit") or ""
            check(commit.startswith(prov["git_commit"]), f"{f}: Source commit {commit!r} vs {prov['git_commit']!r}")
            if f.endswith(".vti"):
                pd = data.GetPointData()
                n = data.GetNumberOfPoints()
                nx, ny, _ = data.GetDimensions()
                check(n == nx * ny and n > 0, f"{f}: {n} points for {nx}x{ny}")
                u = array(pd, "velocity", 3, f)
                for name in ["pressure", "density", "vorticity"]:
                    array(pd, name, 1, f)
                array(pd, "force_density", 3, f)
                array(pd, "stress", 9, f)
                if u is not None:
                    speed = np.hypot(u[:, 0], u[:, 1]).reshape(ny, nx)
                    # the inlet carries the prescribed Poiseuille profile (max u_max), and the flow starts as it
                    inlet = float(np.max(speed[:, 0]))
                    check(abs(inlet - u_max) <= 0.01 * u_max, f"{f}: inlet |u| max {inlet} m/s vs u_max {u_max} m/s (1 %)")
                    if k == 0:
                        umax = float(np.max(speed))
                        check(abs(umax - u_max) <= 1e-6 * u_max, f"{f}: |u| max {umax} m/s at t = 0 vs u_max {u_max} m/s")
                    check(float(np.max(speed)) < 1.5 * u_max, f"{f}: |u| max {np.max(speed)} m/s above 1.5 u_max")
            else:
                pd, cd = data.GetPointData(), data.GetCellData()
                if pd.GetArray("bonded") is not None:
                    b = array(pd, "bonded", 1, f)
                    array(pd, "bond_force", 3, f)
                    check(set(np.unique(b)).issubset({0, 1}), f"{f}: bonded not 0/1")
                    check(data.GetNumberOfVerts() == data.GetNumberOfPoints(), f"{f}: one vertex cell per ligand")
                    bonded.append(int(np.sum(b)))
                else:
                    array(pd, "velocity", 3, f)
                    array(pd, "force", 3, f)
                    array(cd, "tension", 1, f)
                    body = array(pd, "body", 1, f)
                    check(data.GetNumberOfLines() == data.GetNumberOfPoints(), f"{f}: one line cell per element")
                    if body is not None:
                        body_counts.add(len(np.unique(body)))
                        pts = vtk_to_numpy(data.GetPoints().GetData())[:, :2]
                        p0 = perimeter(pts[body == 0])
                        if k == 0:
                            first_perimeter = p0
                        if k == len(entries) - 1:
                            last_perimeter = p0
    check(counts["vti"] > 0, "no .vti file")
    check(len(body_counts) <= 1, f"number of bodies changes between snapshots: {body_counts}")
    dp = summary.get("delta_p_final")
    if dp is not None and first_perimeter:
        got = last_perimeter / first_perimeter - 1.0
        check(abs(got - dp) <= 1e-9 + 1e-6 * abs(dp), f"perimeter change {got} vs summary delta_p_final {dp}")
    nl = summary.get("n_l_final")
    if bonded and nl is not None and bonded[0] > 0:
        got = bonded[-1] / bonded[0]
        check(abs(got - nl) <= 1e-12, f"bonded fraction {got} vs summary n_l_final {nl}")
    print(
        f"vtk_readback: {counts['vti']} .vti, {counts['vtp']} .vtp read with VTK; "
        f"bodies {sorted(body_counts)}, bonded {bonded[:1]}..{bonded[-1:]}; {len(failures)} failure(s)"
    )
    for m in failures:
        print("FAIL:", m)
    return 1 if failures else 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
