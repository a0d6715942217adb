"""The algebra G(4,1) against kingdon (an independent GA library) and identities."""
import copy
import pickle

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given
from hypothesis import strategies as st

import cgakin
from cgakin import E, I, Multivector, e0, e1, e2, e3, einf, em, ep

from _oracle import from_kingdon, rel_err, to_kingdon

N_ORACLE = 1000
GRADE = np.array([bin(k).count("1") for k in range(32)])


def random_mvs(rng, n, grades=None):
    out = rng.standard_normal((n, 32))
    if grades is not None:
        out[:, ~np.isin(GRADE, grades)] = 0.0
    return [Multivector(row) for row in out]


@pytest.fixture(scope="module")
def pairs():
    rng = np.random.default_rng(1234)
    return list(zip(random_mvs(rng, N_ORACLE), random_mvs(rng, N_ORACLE)))


BINARY = {
    "gp": (lambda a, b: a * b, lambda a, b: a * b),
    "op": (lambda a, b: a ^ b, lambda a, b: a ^ b),
    "lc": (lambda a, b: a | b, lambda a, b: a.lc(b)),
    "rc": (lambda a, b: a.rc(b), lambda a, b: a.rc(b)),
    "regressive": (lambda a, b: a & b, lambda a, b: a.rp(b)),
}
UNARY = {
    "reverse": (lambda a: ~a, lambda a: ~a),
    "involute": (lambda a: a.involute(), lambda a: a.involute()),
    "conjugate": (lambda a: a.conjugate(), lambda a: a.conjugate()),
    "dual": (lambda a: a.dual(), lambda a: a.polarity()),  # X I^-1
    "undual": (lambda a: a.undual(), lambda a: a.unpolarity()),
}


@pytest.mark.parametrize("name", sorted(BINARY))
def test_binary_products_match_kingdon(kalg, pairs, name):
    ours, theirs = BINARY[name]
    worst = 0.0
    for a, b in pairs:
        ref = from_kingdon(theirs(to_kingdon(kalg, a), to_kingdon(kalg, b)))
        worst = max(worst, rel_err(ours(a, b).to_array(), ref))
    assert worst < 1e-12, f"{name}: worst relative error {worst:.2e}"


@pytest.mark.parametrize("name", sorted(UNARY))
def test_unary_operations_match_kingdon(kalg, pairs, name):
    ours, theirs = UNARY[name]
    worst = max(rel_err(ours(a).to_array(), from_kingdon(theirs(to_kingdon(kalg, a)))) for a, _ in pairs)
    assert worst < 1e-12, f"{name}: worst relative error {worst:.2e}"


def test_scalar_product_and_norm_match_kingdon(kalg, pairs):
    for a, b in pairs[:200]:
        ka, kb = to_kingdon(kalg, a), to_kingdon(kalg, b)
        assert a.sp(b) == pytest.approx(float(ka.sp(kb).e), rel=1e-12, abs=1e-12)
        assert a.norm2() == pytest.approx(float((ka * ~ka).e), rel=1e-12, abs=1e-12)


def left_matrix(kalg, X):
    """32x32 matrix of Y -> X Y, built from kingdon's product (independent of cgakin)."""
    kx = to_kingdon(kalg, X)
    cols = []
    for j in range(32):
        ej = np.zeros(32)
        ej[j] = 1.0
        cols.append(from_kingdon(kx * to_kingdon(kalg, Multivector(ej))))  # stored blade j
    return np.array(cols).T


def test_general_inverse_matches_linear_solve(kalg):
    rng = np.random.default_rng(7)
    for X in random_mvs(rng, 100):
        L = left_matrix(kalg, X)
        ref = np.linalg.solve(L, np.eye(32)[0])
        assert rel_err(X.inv().to_array(), ref) < 1e-10
        assert (X * X.inv()).isclose(Multivector(1.0), atol=1e-10)


def test_versor_inverse(rng):
    # products of random vectors are versors: V^-1 = ~V / (V ~V)
    for _ in range(100):
        vs = random_mvs(rng, 3, grades=[1])
        V = vs[0] * vs[1] * vs[2]
        assert (V * V.inv()).isclose(Multivector(1.0), atol=1e-12)
        n = (V * ~V).scalar()
        assert rel_err(V.inv().to_array(), (~V).to_array() / n) < 1e-12


@pytest.mark.parametrize("null", [e0, einf, cgakin.up([1.0, -2.0, 0.5]), Multivector(), 1 + e1])
def test_non_invertible_raises(null):
    with pytest.raises(ValueError, match="invert"):
        null.inv()
    with pytest.raises(ValueError):
        Multivector(1.0) / null


def test_basis_identities():
    assert e0 * e0 == Multivector() and einf * einf == Multivector()  # (7)
    assert (einf | e0).scalar() == -1.0  # (7)
    assert (e0 | einf).scalar() == -1.0
    assert I * I == Multivector(-1.0)
    assert ((einf ^ e0) - E).isclose(Multivector())  # (8)
    assert ep * em == E
    assert (E * E).scalar() == 1.0
    assert e0 == 0.5 * (em - ep) and einf == em + ep  # (5), (6)
    assert (e1 * e2 * e3 * ep * em) == I


@given(st.lists(st.floats(-10, 10), min_size=6, max_size=6))
def test_conformal_points_inner_product(xs):
    x, y = np.array(xs[:3]), np.array(xs[3:])
    X, Y = cgakin.up(x), cgakin.up(y)
    d2 = float(np.sum((x - y) ** 2))
    assert (X | Y).scalar() == pytest.approx(-0.5 * d2, rel=1e-12, abs=1e-11)
    assert (X * X).isclose(Multivector(), atol=1e-11 * (1 + x @ x))
    assert np.allclose(cgakin.down(X), x, rtol=1e-14, atol=1e-14)


def test_up_down_vectorized(rng):
    x = rng.uniform(-5, 5, (1000, 3))
    U = cgakin.up(x)
    assert U.shape == (1000, 32)
    # each row equals the single-point form (eq 9) written out by hand
    ref = np.zeros((1000, 32))
    h = 0.5 * np.sum(x * x, axis=1)
    ref[:, [1, 2, 4]] = x
    ref[:, 8] = 1.0  # e0 (stored blade 8, null basis)
    ref[:, 16] = h  # einf
    assert np.allclose(U, ref, rtol=0, atol=1e-14)
    assert np.allclose(cgakin.down(U), x, atol=1e-13)
    assert np.allclose(cgakin.down(3.0 * U), x, atol=1e-13)  # weight-normalized


def test_table_I_duality_sphere_and_plane(rng):
    for _ in range(50):
        c, r = rng.uniform(-2, 2, 3), rng.uniform(0.1, 3)
        s = cgakin.up(c) - 0.5 * r * r * einf  # (15)
        assert (s * s).scalar() == pytest.approx(r * r)  # (16)
        assert (einf | s).scalar() == pytest.approx(-1.0)  # (17)
        # four points on the sphere, s* = a^b^c^d (21) is dual to s up to scale
        d = rng.standard_normal((4, 3))
        pts = c + r * d / np.linalg.norm(d, axis=1, keepdims=True)
        P = [cgakin.up(p) for p in pts]
        sstar = P[0] ^ P[1] ^ P[2] ^ P[3]
        s_back = sstar.undual()
        s_back = s_back * (-1.0 / (einf | s_back).scalar())
        assert s_back.isclose(s, rtol=1e-9, atol=1e-9)
        # x . s = 0 for points on the sphere (14); x ^ s* = 0 (20)
        for X in P:
            assert abs((X | s).scalar()) < 1e-12
            assert (X ^ sstar).isclose(Multivector(), atol=1e-10)


def test_dual_swaps_outer_and_inner(rng):
    for _ in range(100):
        a = random_mvs(rng, 1, grades=[1])[0]
        B = random_mvs(rng, 1)[0]
        assert ((a ^ B).dual()).isclose(a | B.dual(), atol=1e-12)
        assert B.dual().undual().isclose(B, atol=1e-15)


def test_associativity_and_distributivity(rng):
    for _ in range(200):
        a, b, c = random_mvs(rng, 3)
        assert ((a * b) * c).isclose(a * (b * c), atol=1e-11)
        assert (a * (b + c)).isclose(a * b + a * c, atol=1e-12)
        assert ((a ^ b) ^ c).isclose(a ^ (b ^ c), atol=1e-11)


# ----------------------------------------------------------------- exp / log
def expm_oracle(kalg, B):
    return scipy.linalg.expm(left_matrix(kalg, B))[:, 0]


@pytest.mark.parametrize("kind", ["rotation", "translation", "screw", "dilation", "boost", "mixed"])
def test_exp_matches_matrix_exponential(kalg, kind):
    rng = np.random.default_rng(["rotation", "translation", "screw", "dilation", "boost", "mixed"].index(kind))
    blades = {  # orthonormal 2-blades (e+ e- = E, e_i e+-): written as products, not stored names
        "rotation": [e1 ^ e2, e1 ^ e3, e2 ^ e3],
        "dilation": [cgakin.ep ^ cgakin.em],
        "boost": [e1 ^ cgakin.ep, e2 ^ cgakin.em, e3 ^ cgakin.ep],
        "mixed": None,
    }
    for _ in range(40):
        if kind == "translation":
            t = rng.uniform(-2, 2, 3)
            B = -0.5 * ((t[0] * e1 + t[1] * e2 + t[2] * e3) ^ einf)
        elif kind == "screw":
            L = Multivector({"e12": rng.normal(), "e13": rng.normal(), "e23": rng.normal()})
            B = L + (Multivector({"e1": rng.normal(), "e2": rng.normal(), "e3": rng.normal()}) ^ einf)
        elif blades[kind] is None:
            B = Multivector(rng.standard_normal(32)).grade(2)
        else:
            B = Multivector()
            for b in blades[kind]:
                B = B + rng.uniform(-2, 2) * b
        ref = expm_oracle(kalg, B)
        got = cgakin.exp(B).to_array()
        assert rel_err(got, ref) < 1e-12, (kind, str(B))


def test_exp_rejects_non_bivectors():
    with pytest.raises(ValueError, match="bivector"):
        cgakin.exp(e1)
    with pytest.raises(ValueError, match="bivector"):
        cgakin.exp(Multivector(1.0) + Multivector.blade("e12"))


def random_screw(rng, max_angle):
    axis = rng.standard_normal(3)
    axis /= np.linalg.norm(axis)
    ang = rng.uniform(0, max_angle)
    rot = Multivector({"e23": axis[0] * ang, "e13": -axis[1] * ang, "e12": axis[2] * ang})
    t = rng.uniform(-2, 2, 3)
    return rot + ((t[0] * e1 + t[1] * e2 + t[2] * e3) ^ einf)


def test_exp_log_round_trip(rng):
    for _ in range(500):
        B = random_screw(rng, 2 * np.pi)
        M = cgakin.exp(B)
        assert (M * ~M).isclose(Multivector(1.0), atol=1e-12)
        assert cgakin.exp(cgakin.log_motor(M)).isclose(M, atol=1e-10)
        # principal range (rotation half-angle < pi/2): log(exp(B)) == B
        Bs = random_screw(rng, 1.5)
        assert cgakin.log_motor(cgakin.exp(Bs)).isclose(Bs, atol=1e-10)


def test_log_rejects_non_motors():
    with pytest.raises(ValueError):
        cgakin.log_motor(2.0 * Multivector(1.0))
    with pytest.raises(ValueError):
        cgakin.log_motor(Multivector({"1": 1.0, "epm": 0.3}))


def test_translator_sign_eq53():
    """T = exp(-1/2 t einf) = 1 - 1/2 t einf translates by +t; eq (53) prints 1 + 1/2 a einf."""
    t = np.array([0.4, -1.2, 2.0])
    tv = t[0] * e1 + t[1] * e2 + t[2] * e3
    T = cgakin.exp(-0.5 * (tv ^ einf))
    assert T.isclose(1 - 0.5 * (tv * einf))
    x = np.array([1.0, 2.0, 3.0])
    assert np.allclose(cgakin.down(T >> cgakin.up(x)), x + t, atol=1e-14)


def test_rotor_rotates_right_handed():
    """exp(-theta/2 e12) rotates e1 towards e2 by theta (eq 55)."""
    th = 0.7
    R = cgakin.exp(-0.5 * th * Multivector.blade("e12"))
    y = cgakin.down(R >> cgakin.up([1.0, 0.0, 0.0]))
    assert np.allclose(y, [np.cos(th), np.sin(th), 0.0], atol=1e-15)


def test_reflection_of_a_point_in_a_plane():
    """x' = -pi x pi^-1 (eq 50): the odd versor action of a plane (n, d) = n + d einf."""
    n, d = np.array([0.0, 0.0, 1.0]), 1.5
    plane = n[0] * e1 + n[1] * e2 + n[2] * e3 + d * einf
    x = np.array([0.3, -0.4, 0.2])
    y = plane >> cgakin.up(x)
    assert np.allclose(cgakin.down(y), [0.3, -0.4, 2 * d - 0.2], atol=1e-14)
    assert (einf | y).scalar() == pytest.approx(-1.0)  # still a normalized point, same sign


# ----------------------------------------------------------------- Python API
def test_str_repr_and_pickle(rng):
    X = Multivector({"1": 1.0, "e12": 3.0, "e1i": -0.5})
    assert str(X) == "1 + 3 e12 - 0.5 e1i"
    assert str(Multivector()) == "0"
    for Y in random_mvs(rng, 20) + [X]:
        assert eval(repr(Y), {"Multivector": Multivector}) == Y
        assert pickle.loads(pickle.dumps(Y)) == Y
        assert copy.deepcopy(Y) == Y
    assert Multivector.from_array(X.to_array()) == X


def test_numpy_scalars_defer_to_multivector():
    X = np.float64(2.0) * e1
    assert isinstance(X, Multivector) and X == 2 * e1
    assert isinstance(e1 * np.float64(2.0), Multivector)
    assert isinstance(np.float64(1.0) + e1, Multivector)


def test_scalar_arithmetic_and_indexing():
    X = Multivector({"e12": 2.0})
    assert (X + 1)["1"] == 1.0 and (1 + X)[0] == 1.0
    assert (X - 1)[0] == -1.0 and (1 - X)["e12"] == -2.0
    assert (2 * X)["e12"] == 4.0 and (X * 2) == 2 * X and (X / 2)["e12"] == 1.0
    assert (1 / Multivector(4.0)) == Multivector(0.25)
    assert X == Multivector.blade("e12") * 2
    assert X.grades() == [2]
    assert len(X) == 32
    assert X[3] == 2.0
    with pytest.raises(IndexError):
        X[32]
    with pytest.raises(ValueError, match="unknown blade"):
        X["e21"]


def test_bad_input_errors():
    bad = np.zeros(32)
    bad[5] = np.nan
    with pytest.raises(ValueError, match="not finite"):
        Multivector(bad)
    with pytest.raises(ValueError, match=r"\(32,\)"):
        Multivector(np.zeros(31))
    with pytest.raises(ValueError, match=r"expected shape \(3,\) or \(N,3\), got \(4,\)"):
        cgakin.up(np.zeros(4))
    with pytest.raises(ValueError, match=r"\(N,3\), got \(2,2\)"):
        cgakin.up(np.zeros((2, 2)))
    with pytest.raises(ValueError, match="NaN"):
        cgakin.up([0.0, np.inf, 1.0])
    with pytest.raises(ValueError, match="not finite"):
        e1 * float("nan")
    with pytest.raises(ValueError, match="zero weight"):
        cgakin.down(einf)
    with pytest.raises(ValueError, match="vector"):
        cgakin.down(Multivector.blade("e12"))
    with pytest.raises(ValueError, match="numeric"):
        cgakin.up("abc")
    with pytest.raises(ValueError, match="mixes even and odd"):
        (1 + e1) >> e2


def test_motor_sandwich_operator_matches_explicit_product(rng):
    for _ in range(100):
        M = cgakin.exp(random_screw(rng, 3.0))
        X = cgakin.up(rng.uniform(-3, 3, 3))
        assert (M >> X).isclose(M * X * ~M, atol=1e-12)
