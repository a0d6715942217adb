#!/usr/bin/env python3
"""Generate the unrolled product kernels of G(4,1).

Run:  python3 cpp/codegen/gen_kernels.py [OUTDIR]
(default OUTDIR: cpp/include/cgakin/algebra/generated).

The output is committed.  ``tests/python/test_codegen.py`` regenerates it
into a temporary folder and checks that nothing changed (the Sophus habit),
so the tables below are the single source of the kernels.

Conventions (docs/design.md section 2): blade k of the 32 stored coefficients
is the outer product of the null-basis vectors (e1, e2, e3, e0, einf) whose
bits are set in k, factors in ascending order (bit 3 = e0, bit 4 = einf): index
24 is e0 ^ einf, index 31 is e1 ^ e2 ^ e3 ^ e0 ^ einf.  The products are
expanded exactly (Fractions) through the orthonormal basis (e1, e2, e3, e+, e-),
e_i^2 = e+^2 = 1, e-^2 = -1, e0 = (e- - e+)/2, einf = e- + e+, and projected
back onto the stored blades; the coefficients of the kernels are integers
because the Gram matrix of the null basis is (e0 . einf = -1).  Storing e0 and
einf directly (not e+, e-) keeps each coefficient homogeneous in length, so a
sphere's centre at 1e6 is not cancelled by its einf part.

Two families are generated:

* dense products on the 32 coefficients (geometric, outer, left and right
  contraction, regressive, scalar product), one output line per blade;
* typed kernels on small coefficient sets, written in a basis that need not
  be made of orthonormal blades:
    - motor  (8):  1, e12, e13, e23, e1inf, e2inf, e3inf, e123inf
    - vector (5):  e1, e2, e3, e0, einf           (grade-1 storage order)
    - bivector (10): the grade-2 blades in storage order
  Products are expanded exactly with rational coefficients; a sandwich
  M X ~M is expanded in two stages through an intermediate in orthonormal
  coordinates, and the compiler folds the rest.
"""
from __future__ import annotations

import sys
from fractions import Fraction
from pathlib import Path

N = 5
DIM = 1 << N
METRIC = [1, 1, 1, 1, -1]


def popcount(x: int) -> int:
    return bin(x).count("1")


def reorder_sign(a: int, b: int) -> int:
    a >>= 1
    s = 0
    while a:
        s += popcount(a & b)
        a >>= 1
    return -1 if s & 1 else 1


def blade_gp(a: int, b: int) -> tuple[int, int]:
    """(sign, blade) of the geometric product of basis blades a and b."""
    s = reorder_sign(a, b)
    common = a & b
    for i in range(N):
        if common >> i & 1:
            s *= METRIC[i]
    return s, a ^ b


def blade_name(k: int) -> str:
    """Name of stored blade k: factors 1, 2, 3, o (e0), i (einf), e.g. 'e12', 'e1i', 'eoi'."""
    if k == 0:
        return "1"
    return "e" + "".join(["1", "2", "3", "o", "i"][i] for i in range(N) if k >> i & 1)


# --- products as filters on blade pairs -------------------------------------
def keep_gp(a, b):
    return True


def keep_op(a, b):
    return a & b == 0


def keep_lc(a, b):
    return (a & b) == a  # grade(result) = grade(b) - grade(a)


def keep_rc(a, b):
    return (a & b) == b


def keep_sp(a, b):
    return a == b


PRODUCTS = {"gp": keep_gp, "op": keep_op, "lc": keep_lc, "rc": keep_rc}


def ortho_product(x: list[Fraction], y: list[Fraction], keep) -> list[Fraction]:
    """Product of two 32-vectors in orthonormal coordinates, blade pairs filtered by keep."""
    r = [Fraction(0)] * DIM
    for a in range(DIM):
        if x[a] == 0:
            continue
        for b in range(DIM):
            if y[b] == 0 or not keep(a, b):
                continue
            s, k = blade_gp(a, b)
            r[k] += s * x[a] * y[b]
    return r


def complement(a: int) -> tuple[int, int]:
    """Right complement of orthonormal blade a: (sign, c) with a ^ (sign e_c) = +I (metric-free)."""
    c = (DIM - 1) ^ a
    return reorder_sign(a, c), c


def ortho_regressive(x: list[Fraction], y: list[Fraction]) -> list[Fraction]:
    """a v b = comp^-1(comp(a) ^ comp(b)) in orthonormal coordinates (no I^-1 used)."""
    r = [Fraction(0)] * DIM
    for a in range(DIM):
        if x[a] == 0:
            continue
        sa, ca = complement(a)
        for b in range(DIM):
            if y[b] == 0:
                continue
            sb, cb = complement(b)
            if ca & cb:
                continue
            so = reorder_sign(ca, cb)
            k = (DIM - 1) ^ (ca | cb)     # comp^-1(e_w) = s e_k with comp(e_k) = s e_w
            sk, _ = complement(k)
            r[k] += sa * sb * so * sk * x[a] * y[b]
    return r


def _ortho_vectors() -> list[list[Fraction]]:
    """e1, e2, e3, e0, einf in orthonormal coordinates (bits 0..4 of the stored blades)."""
    v = [[Fraction(0)] * DIM for _ in range(N)]
    for i in range(3):
        v[i][1 << i] = Fraction(1)
    v[3][8], v[3][16] = Fraction(-1, 2), Fraction(1, 2)   # e0 = (e- - e+)/2
    v[4][8], v[4][16] = Fraction(1), Fraction(1)          # einf = e- + e+
    return v


def _storage_basis() -> list[list[Fraction]]:
    """Stored blade k as a 32-vector in orthonormal coordinates: the ascending outer product of its factors."""
    vecs = _ortho_vectors()
    basis = []
    for k in range(DIM):
        x = [Fraction(0)] * DIM
        x[0] = Fraction(1)
        for i in range(N):
            if k >> i & 1:
                x = ortho_product(x, vecs[i], keep_op)
        basis.append(x)
    return basis


STORAGE = _storage_basis()


def inverse(m: list[list[Fraction]]) -> list[list[Fraction]]:
    """Exact inverse of a square matrix of Fractions (Gauss-Jordan)."""
    n = len(m)
    aug = [row[:] + [Fraction(int(i == j)) for j in range(n)] for i, row in enumerate(m)]
    for c in range(n):
        p = next(r for r in range(c, n) if aug[r][c] != 0)
        aug[c], aug[p] = aug[p], aug[c]
        piv = aug[c][c]
        aug[c] = [v / piv for v in aug[c]]
        for r in range(n):
            if r != c and aug[r][c] != 0:
                f = aug[r][c]
                aug[r] = [v - f * w for v, w in zip(aug[r], aug[c])]
    return [row[n:] for row in aug]


# P with P[i] . (orthonormal coordinates) = stored coefficient i: the inverse of the matrix
# whose columns are the stored blades.
TO_STORAGE = inverse([[STORAGE[k][j] for k in range(DIM)] for j in range(DIM)])


def to_storage(x: list[Fraction]) -> list[Fraction]:
    nz = [(j, v) for j, v in enumerate(x) if v != 0]
    return [sum((TO_STORAGE[i][j] * v for j, v in nz), Fraction(0)) for i in range(DIM)]


def storage_table(product) -> list[list[tuple[Fraction, int, int]]]:
    """Per stored output blade k, the terms (coefficient, i, j) of a[i] b[j] for a bilinear product."""
    rows: list[list[tuple[Fraction, int, int]]] = [[] for _ in range(DIM)]
    for i in range(DIM):
        for j in range(DIM):
            r = to_storage(product(STORAGE[i], STORAGE[j]))
            for k in range(DIM):
                if r[k] != 0:
                    rows[k].append((r[k], i, j))
    return rows


def dense_kernel(name: str, keep) -> str:
    rows = storage_table(lambda x, y: ortho_product(x, y, keep))
    out = [f"// {name}: r = a {name} b over all 32 coefficients.",
           f"inline void {name}_dense(const double* CGAKIN_RESTRICT a, const double* CGAKIN_RESTRICT b,",
           f"                          double* CGAKIN_RESTRICT r) noexcept {{"]
    for k, terms in enumerate(rows):
        if not terms:
            out.append(f"  r[{k}] = 0.0;")
            continue
        expr = _sum_expr([(c, f"a[{a}]*b[{b}]") for c, a, b in terms])
        out.append(f"  r[{k}] = {expr};  // {blade_name(k)}")
    out.append("}")
    return "\n".join(out)


def rp_kernel() -> str:
    """Regressive product a v b = comp^-1(comp(a) ^ comp(b)), metric-free (no I^-1 used)."""
    rows = storage_table(ortho_regressive)
    out = ["// rp: regressive product a v b = comp^-1(comp(a) ^ comp(b)) with the metric-free right",
           "// complement of the orthonormal blades (a ^ comp(a) = I = e1 e2 e3 e+ e-); it is the meet",
           "// of outer-product-form blades (eq 25).",
           "inline void rp_dense(const double* CGAKIN_RESTRICT a, const double* CGAKIN_RESTRICT b,",
           "                     double* CGAKIN_RESTRICT r) noexcept {"]
    for k, terms in enumerate(rows):
        expr = _sum_expr([(c, f"a[{a}]*b[{b}]") for c, a, b in terms]) if terms else "0.0"
        out.append(f"  r[{k}] = {expr};  // {blade_name(k)}")
    out.append("}")
    return "\n".join(out)


def sp_kernel() -> str:
    rows = storage_table(lambda x, y: ortho_product(x, y, keep_sp))
    terms = [(c, f"a[{a}]*b[{b}]") for c, a, b in rows[0]]
    return ("// scalar product <a b>_0.\n"
            "inline double sp_dense(const double* CGAKIN_RESTRICT a, const double* CGAKIN_RESTRICT b) noexcept {\n"
            f"  return {_sum_expr(terms)};\n}}")


def _fmt_coef(c: Fraction) -> str:
    if c.denominator == 1:
        return f"{c.numerator}.0"
    return f"({c.numerator}.0/{c.denominator}.0)"


def _sum_expr(terms: list[tuple[Fraction, str]]) -> str:
    parts = []
    for c, t in terms:
        if c == 0:
            continue
        mag = abs(c)
        body = t if mag == 1 else f"{_fmt_coef(mag)}*{t}"
        sign = "-" if c < 0 else "+"
        parts.append((sign, body))
    if not parts:
        return "0.0"
    s = ("-" if parts[0][0] == "-" else "") + parts[0][1]
    for sign, body in parts[1:]:
        s += f" {sign} {body}"
    return s


# --- typed bases --------------------------------------------------------------
def vec32(d: dict[int, Fraction]) -> list[Fraction]:
    v = [Fraction(0)] * DIM
    for k, c in d.items():
        v[k] += Fraction(c)
    return v


E1, E2, E3, EP, EM = 1, 2, 4, 8, 16
HALF = Fraction(1, 2)


def gp32(x: list[Fraction], y: list[Fraction]) -> list[Fraction]:
    r = [Fraction(0)] * DIM
    for a in range(DIM):
        if x[a] == 0:
            continue
        for b in range(DIM):
            if y[b] == 0:
                continue
            s, k = blade_gp(a, b)
            r[k] += s * x[a] * y[b]
    return r


def blade32(k: int) -> list[Fraction]:
    return vec32({k: 1})


EINF = vec32({EM: 1, EP: 1})


def wedge_einf(k: int) -> list[Fraction]:
    """blade k (Euclidean) ^ einf as a 32-vector (k has no e+/e- bits)."""
    r = [Fraction(0)] * DIM
    for b, c in ((EP, 1), (EM, 1)):
        s, kk = blade_gp(k, b)
        r[kk] += s * c
    return r


MOTOR_BASIS = [
    ("1", blade32(0)),
    ("e12", blade32(E1 | E2)),
    ("e13", blade32(E1 | E3)),
    ("e23", blade32(E2 | E3)),
    ("e1inf", wedge_einf(E1)),
    ("e2inf", wedge_einf(E2)),
    ("e3inf", wedge_einf(E3)),
    ("e123inf", wedge_einf(E1 | E2 | E3)),
]
VECTOR_BASIS = [(blade_name(k), STORAGE[k]) for k in (1, 2, 4, 8, 16)]
BIVECTOR_BLADES = [k for k in range(DIM) if popcount(k) == 2]
BIVECTOR_BASIS = [(blade_name(k), STORAGE[k]) for k in BIVECTOR_BLADES]
# A Euclidean point with weight 1 and no einf part: x + e0.  The einf part of
# a point is invariant under rigid motors (M einf ~M = einf), so the Euclidean
# image of up(x) only needs x + e0.
E0 = vec32({EM: HALF, EP: -HALF})
EUCLID_BASIS = [("e1", blade32(E1)), ("e2", blade32(E2)), ("e3", blade32(E3)), ("e0", E0)]


def left_inverse(basis: list[list[Fraction]]) -> list[list[Fraction]]:
    """Exact (B^T B)^-1 B^T for the 32 x n matrix B of basis columns."""
    n = len(basis)
    g = [[sum(basis[i][k] * basis[j][k] for k in range(DIM)) for j in range(n)] for i in range(n)]
    ginv = inverse(g)
    return [[sum(ginv[i][j] * basis[j][k] for j in range(n)) for k in range(DIM)] for i in range(n)]


class Sym:
    """A typed element: a list of (expression string, 32-vector) terms."""

    def __init__(self, items: list[tuple[str, list[Fraction]]]):
        self.items = items


def typed_input(var: str, basis, signs=None) -> Sym:
    signs = signs or [1] * len(basis)
    return Sym([(f"{var}[{i}]", [s * c for c in v]) for i, ((_, v), s) in enumerate(zip(basis, signs))])


def product_32(x: Sym, y: Sym) -> list[dict[str, Fraction]]:
    """Per output blade, {monomial: coefficient}."""
    out: list[dict[str, Fraction]] = [dict() for _ in range(DIM)]
    for ex, vx in x.items:
        for ey, vy in y.items:
            p = gp32(vx, vy)
            mono = f"{ex}*{ey}"
            for k in range(DIM):
                if p[k] != 0:
                    out[k][mono] = out[k].get(mono, Fraction(0)) + p[k]
    return out


def emit_locals(prefix: str, rows: list[dict[str, Fraction]], lines: list[str]) -> Sym:
    items = []
    for k, terms in enumerate(rows):
        terms = {m: c for m, c in terms.items() if c != 0}
        if not terms:
            continue
        name = f"{prefix}{k}"
        lines.append(f"  const double {name} = {_sum_expr(sorted(((c, m) for m, c in terms.items()), key=lambda t: t[1]))};")
        items.append((name, blade32(k)))
    return Sym(items)


def emit_output(rows: list[dict[str, Fraction]], out_basis, lines: list[str], out="r") -> None:
    P = left_inverse([v for _, v in out_basis])
    residual_check = [dict(r) for r in rows]
    for i, (bname, _) in enumerate(out_basis):
        acc: dict[str, Fraction] = {}
        for k in range(DIM):
            if P[i][k] == 0:
                continue
            for m, c in rows[k].items():
                acc[m] = acc.get(m, Fraction(0)) + P[i][k] * c
        acc = {m: c for m, c in acc.items() if c != 0}
        lines.append(f"  {out}[{i}] = {_sum_expr(sorted(((c, m) for m, c in acc.items()), key=lambda t: t[1]))};  // {bname}")
    del residual_check


def kernel_product(name, doc, xa, xb, out_basis) -> str:
    lines = [f"// {doc}", f"inline void {name}(const double* CGAKIN_RESTRICT a, const double* CGAKIN_RESTRICT b,",
             "                 double* CGAKIN_RESTRICT r) noexcept {"]
    rows = product_32(xa, xb)
    emit_output(rows, out_basis, lines)
    lines.append("}")
    return "\n".join(lines)


MOTOR_REV_SIGNS = [1, -1, -1, -1, -1, -1, -1, 1]


def kernel_sandwich(name, doc, in_basis, out_basis) -> str:
    lines = [f"// {doc}", f"inline void {name}(const double* CGAKIN_RESTRICT m, const double* CGAKIN_RESTRICT x,",
             "                 double* CGAKIN_RESTRICT r) noexcept {"]
    mx = product_32(typed_input("m", MOTOR_BASIS), typed_input("x", in_basis))
    # Only the intermediate blades that reach an output coefficient are kept.
    P = left_inverse([v for _, v in out_basis])
    mrev = typed_input("m", MOTOR_BASIS, MOTOR_REV_SIGNS)
    needed = set()
    for k in range(DIM):
        if not mx[k]:
            continue
        contrib = product_32(Sym([("t", blade32(k))]), mrev)
        if any(P[i][j] != 0 and contrib[j] for i in range(len(out_basis)) for j in range(DIM)):
            needed.add(k)
    mx = [row if k in needed else {} for k, row in enumerate(mx)]
    t = emit_locals("t", mx, lines)
    rows = product_32(t, mrev)
    emit_output(rows, out_basis, lines)
    lines.append("}")
    return "\n".join(lines)


HEADER = """// Generated by cpp/codegen/gen_kernels.py -- do not edit by hand.
// tests/python/test_codegen.py regenerates this file and fails on any change.
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(1, algebra);

#ifndef CGAKIN_RESTRICT
#  if defined(__GNUC__) || defined(__clang__)
#    define CGAKIN_RESTRICT __restrict__
#  else
#    define CGAKIN_RESTRICT
#  endif
#endif

namespace cgakin::generated {
"""
FOOTER = "\n}  // namespace cgakin::generated\n"


def generate() -> dict[str, str]:
    dense = [dense_kernel(n, f) for n, f in PRODUCTS.items()] + [rp_kernel(), sp_kernel()]
    motor_doc = ("Motor coefficients: " + ", ".join(n for n, _ in MOTOR_BASIS))
    typed = [
        "// " + motor_doc,
        "// Vector coefficients: e1, e2, e3, eo (e0), ei (einf).  Bivector coefficients: "
        + ", ".join(n for n, _ in BIVECTOR_BASIS) + ".",
        kernel_product("motor_mul", "r = a b for motors a, b (8 coefficients each).",
                       typed_input("a", MOTOR_BASIS), typed_input("b", MOTOR_BASIS), MOTOR_BASIS),
        kernel_sandwich("motor_apply_vector", "r = m x ~m, m a motor (8), x a vector (5), r a vector (5).",
                        VECTOR_BASIS, VECTOR_BASIS),
        kernel_sandwich("motor_apply_bivector", "r = m x ~m, m a motor (8), x a bivector (10), r a bivector (10).",
                        BIVECTOR_BASIS, BIVECTOR_BASIS),
        kernel_sandwich("motor_apply_euclid_raw",
                        "Euclidean part of m (x + s e0) ~m: x = (x1,x2,x3,s); r (3) is the image of x/s times s "
                        "for a unit rigid motor m.",
                        EUCLID_BASIS, VECTOR_BASIS[:3]),
        kernel_sandwich("motor_origin_raw",
                        "Euclidean part of m (s e0) ~m: x = (s); r (3) is s times the image of the origin, "
                        "i.e. the translation of a unit rigid motor m when s = 1.",
                        [("e0", E0)], VECTOR_BASIS[:3]),
    ]
    return {
        "dense_products.hpp": HEADER + "\n" + "\n\n".join(dense) + "\n" + FOOTER,
        "motor_kernels.hpp": HEADER + "\n" + "\n\n".join(typed) + "\n" + FOOTER,
    }


def main(argv: list[str]) -> int:
    out = Path(argv[1]) if len(argv) > 1 else Path(__file__).resolve().parents[1] / "include/cgakin/algebra/generated"
    out.mkdir(parents=True, exist_ok=True)
    for fname, text in generate().items():
        (out / fname).write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
