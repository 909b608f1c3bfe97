#!/usr/bin/env python3
"""compare_host_outputs.py REF_OUT NEW_OUT: how far two builds' host outputs differ.

For a round that changes the tracker's floating-point arithmetic (docs/results/performance.md,
"Host"): run scripts/check_host_bitwise.sh REF_DIR NEW_DIR WORK_DIR first, then this script on
WORK_DIR/ref and WORK_DIR/new. It requires everything but the 3D coordinates and residuals to be
identical (the regions' frames, columns and row IDs, the points' order and count, the summary
lines, the evaluations' JSON and detail CSV but their millimetre figures) and prints the largest
difference of the coordinates (mm) and residuals (px) it found, per kind of file.
Exit status 0 when only coordinates and residuals differ, 1 otherwise.
"""
import csv
import json
import math
import os
import struct
import sys

PLY_RECORD = struct.Struct("<fffIBBf")  # x, y, z, frame, xi, eta, residual (host/src/output.cpp)


def read_ply(path):
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode()
    if "property float residual" not in header:
        raise ValueError(f"{path}: unexpected PLY layout")
    body = data[end:]
    return header, [PLY_RECORD.unpack_from(body, i) for i in range(0, len(body), PLY_RECORD.size)]


class Result:
    def __init__(self):
        self.ok = True
        # Largest differences per kind of file: the CSVs print 4-5 decimals, the PLY floats.
        self.max_point = {}
        self.max_residual = {}
        self.kind = ""
        self.files = 0

    def fail(self, message):
        print("differs:", message)
        self.ok = False

    def point(self, a, b):
        self.max_point[self.kind] = max(self.max_point.get(self.kind, 0.0), abs(a - b))

    def residual(self, a, b):
        self.max_residual[self.kind] = max(self.max_residual.get(self.kind, 0.0), abs(a - b))


def compare_ply(ref, new, res, name):
    h0, r0 = read_ply(ref)
    h1, r1 = read_ply(new)
    if h0 != h1 or len(r0) != len(r1):
        res.fail(f"{name}: header or point count")
        return
    for a, b in zip(r0, r1):
        if a[3:6] != b[3:6]:
            res.fail(f"{name}: frame/xi/eta {a[3:6]} against {b[3:6]}")
            return
        for j in range(3):
            res.point(a[j], b[j])
        res.residual(a[6], b[6])


# Columns that may differ by rounding: reconstruct's points.csv (x, y, z, residual) and the
# evaluation's detail CSV (z: the measured depth error's point).
FLOAT_COLUMNS = {"x": "point", "y": "point", "z": "point", "residual": "residual"}


def compare_csv(ref, new, res, name):
    with open(ref, newline="") as f0, open(new, newline="") as f1:
        rows0, rows1 = list(csv.reader(f0)), list(csv.reader(f1))
    if len(rows0) != len(rows1) or rows0[:1] != rows1[:1]:
        res.fail(f"{name}: header or row count")
        return
    header = rows0[0]
    for a, b in zip(rows0[1:], rows1[1:]):
        for col, x, y in zip(header, a, b):
            if x == y:
                continue
            kind = FLOAT_COLUMNS.get(col)
            if kind is None:
                res.fail(f"{name}: column {col}: {x} against {y}")
                return
            getattr(res, kind)(float(x), float(y))


# Millimetre figures of the evaluation's summary (from the points), allowed to move by rounding.
JSON_FLOAT_KEYS = {"rms_mm", "rms_inlier_mm", "max_abs_mm", "mean_top_mm", "inaccurate_pct"}


def compare_json(ref, new, res, name):
    with open(ref) as f0, open(new) as f1:
        j0, j1 = json.load(f0), json.load(f1)
    if len(j0) != len(j1):
        res.fail(f"{name}: entry count")
        return
    for a, b in zip(j0, j1):
        if a.keys() != b.keys():
            res.fail(f"{name}: keys")
            return
        for key in a:
            if a[key] == b[key]:
                continue
            if key not in JSON_FLOAT_KEYS or not math.isclose(a[key], b[key], rel_tol=1e-6):
                res.fail(f"{name}: {key}: {a[key]} against {b[key]}")
                return


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    ref_root, new_root = sys.argv[1], sys.argv[2]
    res = Result()
    for dirpath, _, files in os.walk(ref_root):
        for fname in sorted(files):
            ref = os.path.join(dirpath, fname)
            rel = os.path.relpath(ref, ref_root)
            if rel == "done":
                continue
            new = os.path.join(new_root, rel)
            if not os.path.exists(new):
                res.fail(f"{rel}: missing")
                continue
            res.files += 1
            with open(ref, "rb") as f0, open(new, "rb") as f1:
                if f0.read() == f1.read():
                    continue
            res.kind = os.path.splitext(fname)[1]
            if fname.endswith(".ply"):
                compare_ply(ref, new, res, rel)
            elif fname.endswith(".csv"):
                compare_csv(ref, new, res, rel)
            elif fname.endswith(".json"):
                compare_json(ref, new, res, rel)
            else:
                res.fail(rel)
    kinds = sorted(set(res.max_point) | set(res.max_residual))
    diffs = "; ".join(f"{k}: point {res.max_point.get(k, 0.0):.3g} mm, residual "
                      f"{res.max_residual.get(k, 0.0):.3g} px" for k in kinds) or "none"
    print(f"compare_host_outputs.py: {res.files} files; largest differences ({diffs}); "
          + ("the rest identical" if res.ok else "OTHER FIELDS DIFFER"))
    return 0 if res.ok else 1


if __name__ == "__main__":
    sys.exit(main())
