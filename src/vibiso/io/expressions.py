"""Arithmetic expressions over named parameters, parsed with :mod:`ast`, never ``eval``.

A model file with a ``[parameters]`` table may write any number as a string
such as ``"-beta"``, ``"2*w + 0.1"`` or ``"k_upper * 0.25"``.  The grammar is
numbers, parameter names, ``+ - * / **``, unary ``+``/``-``, parentheses and the
functions in :data:`FUNCTIONS`; anything else is refused when the file is read.

An :class:`Expression` evaluates to a float (:meth:`Expression.value`) or, for
sensitivities, to the value and its gradient with respect to every parameter at
once (:meth:`Expression.gradient`: forward-mode differentiation of the tree on
dual numbers, exact to rounding).
"""

from __future__ import annotations

import ast
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError, did_you_mean

__all__ = ["Expression", "FUNCTIONS", "parse_expression", "MAX_LENGTH"]

#: The functions an expression may call, each with one argument: (value, derivative).
FUNCTIONS: dict[str, tuple[Callable[[float], float], Callable[[float], float]]] = {
    "sqrt": (math.sqrt, lambda x: 0.5 / math.sqrt(x)),
    "sin": (math.sin, math.cos),
    "cos": (math.cos, lambda x: -math.sin(x)),
    "tan": (math.tan, lambda x: 1.0 / math.cos(x) ** 2),
    "radians": (math.radians, lambda x: math.pi / 180.0),
    "degrees": (math.degrees, lambda x: 180.0 / math.pi),
}
#: The longest expression read (a guard against a pathological file, far above any real one).
MAX_LENGTH = 1000

_BINARY = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.Pow: "**"}
_ALLOWED = ("numbers, parameter names, + - * / **, parentheses and the functions "
            + ", ".join(FUNCTIONS))


@dataclass(frozen=True)
class Expression:
    """A parsed expression.

    Attributes
    ----------
    text : str
        As written in the model file.
    names : tuple of str
        The parameter names it uses, in order of first use.
    """

    text: str
    names: tuple[str, ...]
    tree: ast.expr = field(repr=False, compare=False)

    def value(self, values: Mapping[str, float]) -> float:
        """The expression's value; ``values`` gives every name in :attr:`names`.

        Raises
        ------
        ModelError
            On a division by zero, a function outside its domain (``sqrt`` of a
            negative number) or a result that is not finite.
        """
        try:
            result = _evaluate(self.tree, values, None)
        except ZeroDivisionError:
            raise ModelError(f'"{self.text}": division by zero{_at(values, self.names)}') from None
        except (ValueError, OverflowError) as err:
            raise ModelError(f'"{self.text}": {_domain(err)}{_at(values, self.names)}') from None
        except RecursionError:
            raise ModelError(f'the expression "{self.text[:40]}..." is nested too deeply') from None
        if not math.isfinite(result):
            raise ModelError(f'"{self.text}" is not finite ({result}){_at(values, self.names)}')
        return result

    def gradient(self, values: Mapping[str, float], parameters: Sequence[str]
                 ) -> tuple[float, np.ndarray]:
        """The value and its derivatives with respect to ``parameters``, shape ``(n,)``."""
        index = {name: n for n, name in enumerate(parameters)}
        try:
            result = _evaluate(self.tree, values, index)
        except (ZeroDivisionError, ValueError, OverflowError, RecursionError):
            self.value(values)  # the same message as for the value, when it has one
            raise ModelError(f'"{self.text}" has no derivative{_at(values, self.names)} '
                             "(sqrt at 0, or a power whose derivative is infinite)") from None
        if isinstance(result, _Dual):
            return result.value, result.grad
        return float(result), np.zeros(len(parameters))


def parse_expression(text: str, parameters: Mapping[str, float]) -> Expression:
    """Parse ``text``; every name must be one of ``parameters``.

    Raises
    ------
    ModelError
        Saying what is wrong (a syntax error, an operation outside the grammar,
        an unknown name, with the nearest parameter name) and what is allowed.
    """
    if len(text) > MAX_LENGTH:
        raise ModelError(f"an expression of {len(text)} characters; at most {MAX_LENGTH}")
    try:
        tree = ast.parse(text.strip(), mode="eval").body
    except SyntaxError as err:
        raise ModelError(f'cannot read the expression "{text}" ({err.msg}); an expression has '
                         f"{_ALLOWED}") from None
    except (RecursionError, MemoryError):
        raise ModelError(f'the expression "{text[:40]}..." is nested too deeply') from None
    names: list[str] = []
    try:
        _check(tree, text, parameters, names)
    except RecursionError:
        raise ModelError(f'the expression "{text[:40]}..." is nested too deeply') from None
    return Expression(text=text, names=tuple(names), tree=tree)


def _check(node: ast.expr, text: str, parameters: Mapping[str, float], names: list[str]) -> None:
    if isinstance(node, ast.Constant):
        if type(node.value) not in (int, float):
            raise ModelError(f'"{text}": {node.value!r} is not a number; an expression has '
                             f"{_ALLOWED}")
    elif isinstance(node, ast.Name):
        if node.id not in parameters:
            known = ", ".join(parameters) or "none"
            hint = " (a function is called: name(x))" if node.id in FUNCTIONS else ""
            raise ModelError(f'"{text}": unknown parameter "{node.id}"'
                             f"{did_you_mean(node.id, parameters)}{hint}; the file's parameters "
                             f"are: {known}")
        if node.id not in names:
            names.append(node.id)
    elif isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
        _check(node.left, text, parameters, names)
        _check(node.right, text, parameters, names)
    elif isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        _check(node.operand, text, parameters, names)
    elif isinstance(node, ast.Call):
        name = node.func.id if isinstance(node.func, ast.Name) else None
        if name not in FUNCTIONS:
            called = name or ast.unparse(node.func)
            raise ModelError(f'"{text}": unknown function "{called}"'
                             f"{did_you_mean(called, FUNCTIONS)}; the functions are: "
                             f"{', '.join(FUNCTIONS)}")
        if len(node.args) != 1 or node.keywords or isinstance(node.args[0], ast.Starred):
            raise ModelError(f'"{text}": {name}() takes one argument')
        _check(node.args[0], text, parameters, names)
    else:
        what = ast.unparse(node)
        raise ModelError(f'"{text}": "{what}" is not allowed; an expression has {_ALLOWED}')


def _evaluate(node: ast.expr, values: Mapping[str, float], index: Mapping[str, int] | None):
    """The value of a checked tree: floats, or :class:`_Dual` numbers when ``index`` is given."""
    if isinstance(node, ast.Constant):
        assert isinstance(node.value, (int, float))  # _check let only numbers through
        return float(node.value)
    if isinstance(node, ast.Name):
        value = float(values[node.id])
        if index is None or node.id not in index:
            return value
        grad = np.zeros(len(index))
        grad[index[node.id]] = 1.0
        return _Dual(value, grad)
    if isinstance(node, ast.UnaryOp):
        operand = _evaluate(node.operand, values, index)
        return -operand if isinstance(node.op, ast.USub) else operand
    if isinstance(node, ast.Call):
        assert isinstance(node.func, ast.Name)  # _check let only named functions through
        f, df = FUNCTIONS[node.func.id]
        arg = _evaluate(node.args[0], values, index)
        if isinstance(arg, _Dual):
            return _Dual(f(arg.value), df(arg.value) * arg.grad)
        return f(arg)
    assert isinstance(node, ast.BinOp)
    left = _evaluate(node.left, values, index)
    right = _evaluate(node.right, values, index)
    op = type(node.op)
    if op is ast.Add:
        return left + right
    if op is ast.Sub:
        return left - right
    if op is ast.Mult:
        return left * right
    if op is ast.Div:
        return left / right
    return _power(left, right)


def _power(base, exponent):
    if not isinstance(base, _Dual) and not isinstance(exponent, _Dual):
        result = base ** exponent
        if isinstance(result, complex):
            raise ValueError("a negative number to a fractional power")
        return result
    a = base if isinstance(base, _Dual) else _Dual(base, 0.0)
    b = exponent if isinstance(exponent, _Dual) else _Dual(exponent, 0.0)
    value = _power(a.value, b.value)
    grad = b.value * _power(a.value, b.value - 1.0) * a.grad if b.value != 0 else 0.0 * a.grad
    if np.any(b.grad != 0):
        grad = grad + value * math.log(a.value) * b.grad
    return _Dual(value, grad)


class _Dual:
    """A value with its gradient: forward-mode differentiation of an expression."""

    __slots__ = ("grad", "value")

    def __init__(self, value: float, grad) -> None:
        self.value = value
        self.grad = grad

    def __add__(self, other):
        if isinstance(other, _Dual):
            return _Dual(self.value + other.value, self.grad + other.grad)
        return _Dual(self.value + other, self.grad)

    __radd__ = __add__

    def __neg__(self):
        return _Dual(-self.value, -self.grad)

    def __sub__(self, other):
        return self + (-other)

    def __rsub__(self, other):
        return (-self) + other

    def __mul__(self, other):
        if isinstance(other, _Dual):
            return _Dual(self.value * other.value,
                         self.grad * other.value + self.value * other.grad)
        return _Dual(self.value * other, self.grad * other)

    __rmul__ = __mul__

    def __truediv__(self, other):
        if isinstance(other, _Dual):
            value = self.value / other.value
            return _Dual(value, (self.grad - value * other.grad) / other.value)
        return _Dual(self.value / other, self.grad / other)

    def __rtruediv__(self, other):
        value = other / self.value
        return _Dual(value, -value / self.value * self.grad)


def _at(values: Mapping[str, float], names: Sequence[str]) -> str:
    return f" (with {', '.join(f'{n} = {values[n]:g}' for n in names)})" if names else ""


def _domain(err: Exception) -> str:
    if isinstance(err, OverflowError):
        return "the result is too large (beyond double precision)"
    if "power" in str(err):
        return str(err)
    return f"a function outside its domain ({err}, such as sqrt of a negative number)"
