#!/usr/bin/env python3
"""CAD stand-ins Gmsh can mesh for the analytic surfaces of remesh6d.

f2-f4 are graphs z = f(x, y) over [-1, 1]^2. They become one OCC B-spline face
(clamped uniform knots, degree P, N x N poles) interpolating f at the Greville
abscissae. The poles' x and y are the Greville abscissae themselves, so x(u) = u
and y(v) = v exactly (B-splines reproduce linear functions) and the fit error is
the vertical error |z(x, y) - f(x, y)|, measured here on a grid 4x finer than the
poles (between the interpolation sites).

The face is built through the Gmsh C API (libgmsh, via ctypes; the .geo language
of Gmsh 4.8 has no tensor-product B-spline surface) and written as BREP, which
the gmsh binary then meshes like any CAD model.

f1 (the ellipsoid (x/0.8)^2 + (y/0.8)^2 + (z/0.4)^2 = 1) is exact in OCC: a
unit sphere dilated by (0.8, 0.8, 0.4); see f1_ellipsoid.geo.

usage: bspline_standin.py f3 OUT.brep [--poles N] [--degree P] [--check M]
prints one JSON line: {"surface", "poles", "degree", "fit_max", "fit_rms", ...}
"""
import argparse
import ctypes
import ctypes.util
import json
import math
import sys
import time


def height(name):
    if name == "f2":
        return lambda x, y: math.sin(math.pi * x) * math.sin(math.pi * y)
    if name == "f3":
        return lambda x, y: math.tanh(20 * x) - math.tanh(20 * (x - y) - 10)
    if name == "f4":
        return lambda x, y: math.tanh(20 * y) - math.tanh(20 * (x - y) - 10)
    raise SystemExit("unknown surface " + name)


def knot_vector(n, p):
    """Clamped uniform knots on [-1, 1] for n poles of degree p."""
    m = n - p  # number of spans
    return [-1.0] * p + [-1.0 + 2.0 * i / m for i in range(m + 1)] + [1.0] * p


def greville(t, n, p):
    return [sum(t[i + 1:i + p + 1]) / p for i in range(n)]


def find_span(t, n, p, u):
    if u >= t[n]:
        return n - 1
    lo, hi = p, n
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if u < t[mid]:
            hi = mid
        else:
            lo = mid
    return lo


def basis(t, span, p, u):
    """Nonzero B-splines N_{span-p..span}(u) (The NURBS Book, A2.2)."""
    N = [1.0] + [0.0] * p
    left = [0.0] * (p + 1)
    right = [0.0] * (p + 1)
    for j in range(1, p + 1):
        left[j] = u - t[span + 1 - j]
        right[j] = t[span + j] - u
        saved = 0.0
        for r in range(j):
            tmp = N[r] / (right[r + 1] + left[j - r])
            N[r] = saved + right[r + 1] * tmp
            saved = left[j - r] * tmp
        N[j] = saved
    return N


def collocation(t, n, p, sites):
    """Banded collocation matrix as (first column, values) per row."""
    rows = []
    for u in sites:
        s = find_span(t, n, p, u)
        rows.append((s - p, basis(t, s, p, u)))
    return rows


def solve_banded(rows, n, rhs_cols):
    """Solve A X = B (A from collocation(), totally positive: no pivoting)."""
    A = [[0.0] * n for _ in range(n)]
    for i, (c0, vals) in enumerate(rows):
        for k, v in enumerate(vals):
            A[i][c0 + k] = v
    B = [list(r) for r in rhs_cols]  # B[i] = row i, one entry per right-hand side
    bw = max(len(v) for _, v in rows)
    for k in range(n):
        piv = A[k][k]
        for i in range(k + 1, min(n, k + bw)):
            if A[i][k] == 0.0:
                continue
            f = A[i][k] / piv
            Ai, Ak = A[i], A[k]
            for j in range(k, min(n, k + bw)):
                Ai[j] -= f * Ak[j]
            Bi, Bk = B[i], B[k]
            for j in range(len(Bi)):
                Bi[j] -= f * Bk[j]
    for k in range(n - 1, -1, -1):
        Ak = A[k]
        Bk = B[k]
        for i in range(k + 1, min(n, k + bw)):
            if Ak[i] != 0.0:
                Bi = B[i]
                a = Ak[i]
                for j in range(len(Bk)):
                    Bk[j] -= a * Bi[j]
        inv = 1.0 / Ak[k]
        for j in range(len(Bk)):
            Bk[j] *= inv
    return B


def fit(name, n, p):
    f = height(name)
    t = knot_vector(n, p)
    g = greville(t, n, p)
    rows = collocation(t, n, p, g)
    F = [[f(x, y) for y in g] for x in g]          # F[i][j] = f(g_i, g_j)
    W = solve_banded(rows, n, F)                    # A W = F   (over i)
    Wt = [list(c) for c in zip(*W)]                 # rows over j
    Ct = solve_banded(rows, n, Wt)                  # A C^T = W^T
    C = [list(c) for c in zip(*Ct)]                 # C[i][j], pole (g_i, g_j)
    return t, g, C


def check(name, t, n, p, C, m):
    """Max and RMS of |spline - f| on an m x m grid (tensor contraction)."""
    f = height(name)
    xs = [-1.0 + 2.0 * (k + 0.5) / m for k in range(m)]
    bas = []
    for x in xs:
        s = find_span(t, n, p, x)
        bas.append((s - p, basis(t, s, p, x)))
    # T[i][b] = sum_j C[i][j] N_j(y_b)
    T = []
    for i in range(n):
        Ci = C[i]
        T.append([sum(v * Ci[c0 + k] for k, v in enumerate(vals)) for c0, vals in bas])
    emax = 0.0
    esum = 0.0
    for a, (c0, vals) in enumerate(bas):
        x = xs[a]
        for b, y in enumerate(xs):
            z = 0.0
            for k, v in enumerate(vals):
                z += v * T[c0 + k][b]
            e = abs(z - f(x, y))
            esum += e * e
            if e > emax:
                emax = e
    return emax, math.sqrt(esum / (m * m))


def write_brep(path, t, g, C, n, p):
    lib = ctypes.util.find_library("gmsh") or "libgmsh.so"
    gm = ctypes.CDLL(lib)
    ierr = ctypes.c_int(0)
    gm.gmshInitialize(0, None, 0, ctypes.byref(ierr))
    gm.gmshOptionSetNumber(b"General.Terminal", ctypes.c_double(0), ctypes.byref(ierr))
    gm.gmshModelOccAddPoint.restype = ctypes.c_int
    tags = []
    # Gmsh orders the poles with u fastest: index i + j * numPointsU.
    for j in range(n):
        for i in range(n):
            tags.append(gm.gmshModelOccAddPoint(ctypes.c_double(g[i]), ctypes.c_double(g[j]),
                                                ctypes.c_double(C[i][j]), ctypes.c_double(0),
                                                -1, ctypes.byref(ierr)))
    knots = [t[p]] + [t[k] for k in range(p + 1, n) ] + [t[n]]
    mults = [p + 1] + [1] * (n - p - 1) + [p + 1]
    IntArr = ctypes.c_int * len(tags)
    KArr = ctypes.c_double * len(knots)
    MArr = ctypes.c_int * len(mults)
    gm.gmshModelOccAddBSplineSurface.restype = ctypes.c_int
    s = gm.gmshModelOccAddBSplineSurface(
        IntArr(*tags), ctypes.c_size_t(len(tags)), n, -1, p, p,
        None, ctypes.c_size_t(0),
        KArr(*knots), ctypes.c_size_t(len(knots)), KArr(*knots), ctypes.c_size_t(len(knots)),
        MArr(*mults), ctypes.c_size_t(len(mults)), MArr(*mults), ctypes.c_size_t(len(mults)),
        None, ctypes.c_size_t(0), 0, ctypes.byref(ierr))
    if ierr.value != 0 or s <= 0:
        raise SystemExit("gmshModelOccAddBSplineSurface failed (ierr %d)" % ierr.value)
    # Remove the pole points (they are free vertices of the model otherwise).
    dimtags = []
    for tg in tags:
        dimtags += [0, tg]
    DT = ctypes.c_int * len(dimtags)
    gm.gmshModelOccRemove(DT(*dimtags), ctypes.c_size_t(len(dimtags)), 0, ctypes.byref(ierr))
    gm.gmshModelOccSynchronize(ctypes.byref(ierr))
    gm.gmshWrite(path.encode(), ctypes.byref(ierr))
    if ierr.value != 0:
        raise SystemExit("gmshWrite failed")
    gm.gmshFinalize(ctypes.byref(ierr))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("surface", choices=["f2", "f3", "f4"])
    ap.add_argument("out", nargs="?")
    ap.add_argument("--poles", type=int, default=0, help="poles per axis (default: 40 for f2, 240 for f3/f4)")
    ap.add_argument("--degree", type=int, default=5)
    ap.add_argument("--check", type=int, default=0, help="check grid per axis (default 4 x poles)")
    a = ap.parse_args()
    n = a.poles or (40 if a.surface == "f2" else 240)
    t0 = time.time()
    t, g, C = fit(a.surface, n, a.degree)
    t1 = time.time()
    emax, erms = check(a.surface, t, n, a.degree, C, a.check or 4 * n)
    t2 = time.time()
    if a.out:
        write_brep(a.out, t, g, C, n, a.degree)
    print(json.dumps({"surface": a.surface, "poles": n, "degree": a.degree, "fit_max": emax,
                      "fit_rms": erms, "check_grid": a.check or 4 * n,
                      "fit_seconds": round(t1 - t0, 2), "check_seconds": round(t2 - t1, 2)}))


if __name__ == "__main__":
    main()
