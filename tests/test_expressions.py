import math

import casadi as ca
import pytest

from mrsgen.expressions import ExpressionError, parse_time_expression

T = ca.SX.sym("t")


def value(text, t):
    return float(ca.Function("f", [T], [parse_time_expression(text, T)])(t))


@pytest.mark.parametrize("text, expected", [
    ("4 + 1.5*sin(0.22*t)", lambda t: 4 + 1.5 * math.sin(0.22 * t)),
    ("-1 + 1.5*cos(0.13*t)", lambda t: -1 + 1.5 * math.cos(0.13 * t)),
    ("sqrt(t**2 + 1) / exp(0.1*t)", lambda t: math.sqrt(t**2 + 1) / math.exp(0.1 * t)),
    ("atan2(t, 2) - abs(-t) + log(t + 1) + tan(0.1) + pi", lambda t: math.atan2(t, 2) - t
     + math.log(t + 1) + math.tan(0.1) + math.pi),
    (0.5, lambda t: 0.5),
])
def test_whitelisted_expressions_evaluate(text, expected):
    for t in (0.0, 1.3, 7.0):
        assert value(text, t) == pytest.approx(expected(t), rel=1e-12)


@pytest.mark.parametrize("text", [
    "__import__('os').system('touch /tmp/mrsgen_pwned')",
    "t.real", "x + 1", "open('f')", "[t]", "t if t else 1", "lambda: 1", "sin(t, t)",
    "'abc'", "t // 2", "t % 2", "sin(t=1)", "1 +", "", "True", "sinh(t)",
])
def test_expressions_outside_the_whitelist_are_refused(text, tmp_path):
    with pytest.raises(ExpressionError):
        parse_time_expression(text, T)


def test_refused_expression_runs_nothing(tmp_path):
    marker = tmp_path / "pwned"
    with pytest.raises(ExpressionError):
        parse_time_expression(f"__import__('os').system('touch {marker}')", T)
    assert not marker.exists()
