"""
cgakin._core: the compiled core of cgakin (conformal geometric algebra G(4,1)).
"""
from __future__ import annotations
import numpy
import numpy.typing
import typing
__all__: list[str] = ['E', 'I', 'Multivector', 'allclose', 'apply', 'blade_index', 'blade_name', 'down', 'e0', 'e1', 'e2', 'e3', 'einf', 'em', 'ep', 'exp', 'log_motor', 'scalar', 'up']
class Multivector:
    """
    A multivector of the conformal geometric algebra G(4,1) (paper section 2).
    
    Coefficients are stored in bitmask order over the orthonormal basis
    (e1, e2, e3, e+, e-): coefficient k belongs to the blade whose bits are set in
    k, factors ascending (index 3 = e12, 24 = e+-).  Blade names: '1', 'e1', 'e2',
    'e3', 'ep' (e+), 'em' (e-), 'e12', 'e1p', ..., 'e123pm'.
    
    Operators
        a * b    geometric product
        a ^ b    outer product
        a | b    left contraction (the paper's inner product ".")
        a & b    regressive product (meet of outer-product-form blades)
        ~a       reverse
        V >> X   versor action: V X V^-1 (even V) or V X^ V^-1 (odd V)
        + - /    with multivectors and scalars (a / b = a * b.inv())
        ==       exact equality; use a.isclose(b) or cgakin.allclose for tolerance
    
    Python binds ^ | & looser than + - and ==: write parentheses, (a ^ b) + c.
    
    Multivector() is zero, Multivector(2.5) a scalar, Multivector({'e12': 3}) from
    blade names, Multivector(array of 32) from coefficients.
    """
    __array_ufunc__ = None
    __hash__: typing.ClassVar[None] = None
    @staticmethod
    def blade(name: str) -> Multivector:
        """
        The unit blade of the given name, e.g. Multivector.blade('e12').
        """
    @staticmethod
    def from_array(coefficients: typing.Any) -> Multivector:
        """
        From 32 coefficients in bitmask order (DESIGN.md section 2).
        """
    @typing.overload
    def __add__(self, arg0: Multivector) -> Multivector:
        ...
    @typing.overload
    def __add__(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
        ...
    def __and__(self, arg0: Multivector) -> Multivector:
        ...
    def __copy__(self) -> Multivector:
        ...
    def __deepcopy__(self, memo: typing.Any) -> Multivector:
        ...
    @typing.overload
    def __eq__(self, arg0: Multivector) -> bool:
        ...
    @typing.overload
    def __eq__(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> bool:
        ...
    def __getitem__(self, arg0: typing.Any) -> float:
        ...
    def __getstate__(self) -> tuple[numpy.typing.NDArray[numpy.float64]]:
        ...
    @typing.overload
    def __init__(self) -> None:
        ...
    @typing.overload
    def __init__(self, value: typing.Any) -> None:
        ...
    def __invert__(self) -> Multivector:
        ...
    def __len__(self) -> int:
        ...
    @typing.overload
    def __mul__(self, arg0: Multivector) -> Multivector:
        ...
    @typing.overload
    def __mul__(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
        ...
    @typing.overload
    def __ne__(self, arg0: Multivector) -> bool:
        ...
    @typing.overload
    def __ne__(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> bool:
        ...
    def __neg__(self) -> Multivector:
        ...
    @typing.overload
    def __or__(self, arg0: Multivector) -> Multivector:
        ...
    @typing.overload
    def __or__(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
        ...
    def __pos__(self) -> Multivector:
        ...
    def __radd__(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
        ...
    def __repr__(self) -> str:
        ...
    def __rmul__(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
        ...
    def __ror__(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
        ...
    def __rshift__(self, arg0: Multivector) -> Multivector:
        ...
    def __rsub__(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
        ...
    def __rtruediv__(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
        ...
    def __rxor__(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def __str__(self) -> str:
        ...
    @typing.overload
    def __sub__(self, arg0: Multivector) -> Multivector:
        ...
    @typing.overload
    def __sub__(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
        ...
    @typing.overload
    def __truediv__(self, arg0: Multivector) -> Multivector:
        ...
    @typing.overload
    def __truediv__(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
        ...
    @typing.overload
    def __xor__(self, arg0: Multivector) -> Multivector:
        ...
    @typing.overload
    def __xor__(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> Multivector:
        ...
    def conjugate(self) -> Multivector:
        """
        Clifford conjugate.
        """
    def dual(self) -> Multivector:
        """
        X* = X I^-1 (eq 18-19).
        """
    def exp(self) -> Multivector:
        """
        exp of a bivector, in closed form.
        """
    def grade(self, k: typing.SupportsInt | typing.SupportsIndex) -> Multivector:
        """
        Grade projection <X>_k.
        """
    def grades(self, tol: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> list[int]:
        """
        Sorted list of the grades present (coefficients above tol).
        """
    def inv(self) -> Multivector:
        """
        Inverse; ValueError if X is not invertible (e.g. a null vector).
        """
    def involute(self) -> Multivector:
        """
        Grade involution.
        """
    def isclose(self, other: Multivector, rtol: typing.SupportsFloat | typing.SupportsIndex = 1e-09, atol: typing.SupportsFloat | typing.SupportsIndex = 1e-12) -> bool:
        ...
    def lc(self, arg0: Multivector) -> Multivector:
        """
        Left contraction.
        """
    def log(self) -> Multivector:
        """
        log of a unit rigid motor.
        """
    def norm(self) -> float:
        """
        sqrt(|<X ~X>_0|)
        """
    def norm2(self) -> float:
        """
        <X ~X>_0 (signed)
        """
    def rc(self, arg0: Multivector) -> Multivector:
        """
        Right contraction.
        """
    def regressive(self, arg0: Multivector) -> Multivector:
        """
        Regressive product undual(dual(a) ^ dual(b)).
        """
    def reverse(self) -> Multivector:
        ...
    def scalar(self) -> float:
        """
        <X>_0
        """
    def sp(self, arg0: Multivector) -> float:
        """
        Scalar product <a b>_0.
        """
    def to_array(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        The 32 coefficients in bitmask order, a new (32,) array.
        """
    def undual(self) -> Multivector:
        """
        X I, the inverse of dual().
        """
def allclose(a: Multivector, b: Multivector, rtol: typing.SupportsFloat | typing.SupportsIndex = 1e-09, atol: typing.SupportsFloat | typing.SupportsIndex = 1e-12) -> bool:
    ...
def apply(V: Multivector, X: Multivector) -> Multivector:
    """
    Versor action V >> X.
    """
def blade_index(name: str) -> int:
    ...
def blade_name(index: typing.SupportsInt | typing.SupportsIndex) -> str:
    ...
def down(X: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
    """
    Euclidean point of a conformal point (weight-normalized).  A Multivector or (32,) gives (3,);
    (N,32) gives (N,3).
    """
def exp(B: Multivector) -> Multivector:
    """
    exp(B) of a bivector in closed form (rotations, translations, dilations and mixes).
    """
def log_motor(M: Multivector) -> Multivector:
    """
    log of a unit rigid motor: exp(log_motor(M)) == M.
    """
def up(x: typing.Any) -> typing.Any:
    """
    Conformal point x + 1/2 x^2 einf + e0 (eq 9).  x of shape (3,) gives a Multivector;
    (N,3) gives the (N,32) array of their coefficients.
    """
E: Multivector
I: Multivector
e0: Multivector
e1: Multivector
e2: Multivector
e3: Multivector
einf: Multivector
em: Multivector
ep: Multivector
scalar: Multivector
