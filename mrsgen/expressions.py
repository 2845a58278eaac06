"""Expressions of time t from the spec, parsed by a whitelist into CasADi (never run as Python).

The text is parsed with the `ast` module and every node is checked against a short whitelist before
it is translated; anything else (attributes, names other than t and pi, calls of other functions,
subscripts, lambdas, ...) is refused with a message that names what was found.
"""

from __future__ import annotations

import ast
import math
from collections.abc import Callable
from typing import cast

import casadi as ca

FUNCTIONS: dict[str, Callable[..., ca.SX]] = {
    "sin": ca.sin,
    "cos": ca.cos,
    "tan": ca.tan,
    "exp": ca.exp,
    "log": ca.log,
    "sqrt": ca.sqrt,
    "atan2": ca.atan2,
    "abs": ca.fabs,
}
ARITY = {name: (2 if name == "atan2" else 1) for name in FUNCTIONS}
CONSTANTS = {"pi": math.pi}
BINARY: dict[type[ast.operator], Callable[[ca.SX, ca.SX], ca.SX]] = {
    ast.Add: lambda a, b: a + b,
    ast.Sub: lambda a, b: a - b,
    ast.Mult: lambda a, b: a * b,
    ast.Div: lambda a, b: a / b,
    ast.Pow: lambda a, b: a**b,
}
UNARY: dict[type[ast.unaryop], Callable[[ca.SX], ca.SX]] = {
    ast.USub: lambda a: -a, ast.UAdd: lambda a: a}
MAX_LENGTH = 500

ALLOWED = "numbers, t, pi, + - * / **, parentheses and sin cos tan exp log sqrt atan2 abs"


class ExpressionError(ValueError):
    """An expression outside the whitelist; the message says what was found."""


def parse_time_expression(text: str | float | int, t: ca.SX) -> ca.SX:
    """Translate `text` (or a plain number) into a CasADi expression of the symbol `t`."""
    if isinstance(text, bool):
        raise ExpressionError(f"expected a number or an expression of t, found {text!r}")
    if isinstance(text, (int, float)):
        if not math.isfinite(text):
            raise ExpressionError(f"expected a finite number, found {text!r}")
        return ca.SX(float(text))
    if len(text) > MAX_LENGTH:
        raise ExpressionError(f"expected an expression of at most {MAX_LENGTH} characters")
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as err:
        raise ExpressionError(f"expected an expression of t ({ALLOWED}), found {text!r}: "
                              f"syntax error") from err
    return _translate(tree.body, t, text)


def _translate(node: ast.AST, t: ca.SX, text: str) -> ca.SX:
    if isinstance(node, ast.Constant) and type(node.value) in (int, float):
        return ca.SX(float(cast(float, node.value)))
    if isinstance(node, ast.Name) and node.id == "t":
        return t
    if isinstance(node, ast.Name) and node.id in CONSTANTS:
        return ca.SX(CONSTANTS[node.id])
    if isinstance(node, ast.BinOp) and type(node.op) in BINARY:
        left, right = _translate(node.left, t, text), _translate(node.right, t, text)
        return BINARY[type(node.op)](left, right)
    if isinstance(node, ast.UnaryOp) and type(node.op) in UNARY:
        return UNARY[type(node.op)](_translate(node.operand, t, text))
    if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
            and node.func.id in FUNCTIONS and not node.keywords):
        name = node.func.id
        if len(node.args) != ARITY[name]:
            raise ExpressionError(f"{name} takes {ARITY[name]} argument(s), found "
                                  f"{len(node.args)} in {text!r}")
        return FUNCTIONS[name](*(_translate(arg, t, text) for arg in node.args))
    raise ExpressionError(f"expected only {ALLOWED}, found {_describe(node)} in {text!r}")


def _describe(node: ast.AST) -> str:
    if isinstance(node, ast.Name):
        return f"the name '{node.id}'"
    if isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
        return f"a call of '{node.func.id}'"
    if isinstance(node, ast.Constant):
        return f"the constant {node.value!r}"
    return f"'{ast.unparse(node)}' ({type(node).__name__})"
