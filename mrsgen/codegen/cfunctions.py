"""CasADi SX functions -> plain C99 `static` functions with dense row-major arguments.

CasADi computes the derivatives; this module writes its expression graph out as straight-line C.
Writing it here (rather than with CasADi's CodeGenerator) gives code that compiles warning-free with
-Wall -Wextra -pedantic, has no exported helper symbols to clash between packages, no work-array
calling convention, and dense outputs the solver loops can index directly.
"""

from __future__ import annotations

import casadi as ca

UNARY = {
    ca.OP_ASSIGN: "{0}", ca.OP_NEG: "(-{0})", ca.OP_EXP: "exp({0})", ca.OP_LOG: "log({0})",
    ca.OP_SQRT: "sqrt({0})", ca.OP_SQ: "({0}*{0})", ca.OP_TWICE: "(2.0*{0})",
    ca.OP_SIN: "sin({0})", ca.OP_COS: "cos({0})", ca.OP_TAN: "tan({0})",
    ca.OP_ASIN: "asin({0})", ca.OP_ACOS: "acos({0})", ca.OP_ATAN: "atan({0})",
    ca.OP_FABS: "fabs({0})", ca.OP_INV: "(1.0/{0})", ca.OP_SINH: "sinh({0})",
    ca.OP_COSH: "cosh({0})", ca.OP_TANH: "tanh({0})", ca.OP_FLOOR: "floor({0})",
    ca.OP_CEIL: "ceil({0})", ca.OP_NOT: "(!{0})",
    ca.OP_SIGN: "(({0})>0.0?1.0:(({0})<0.0?-1.0:0.0))",
}
BINARY = {
    ca.OP_ADD: "({0}+{1})", ca.OP_SUB: "({0}-{1})", ca.OP_MUL: "({0}*{1})",
    ca.OP_DIV: "({0}/{1})", ca.OP_POW: "pow({0},{1})", ca.OP_CONSTPOW: "pow({0},{1})",
    ca.OP_ATAN2: "atan2({0},{1})", ca.OP_FMIN: "fmin({0},{1})", ca.OP_FMAX: "fmax({0},{1})",
    ca.OP_FMOD: "fmod({0},{1})", ca.OP_LT: "(double)({0}<{1})", ca.OP_LE: "(double)({0}<={1})",
    ca.OP_EQ: "(double)({0}=={1})", ca.OP_NE: "(double)({0}!={1})",
    ca.OP_AND: "(double)({0}&&{1})", ca.OP_OR: "(double)({0}||{1})",
    ca.OP_IF_ELSE_ZERO: "(({0})!=0.0?({1}):0.0)", ca.OP_COPYSIGN: "copysign({0},{1})",
    ca.OP_HYPOT: "hypot({0},{1})",
}


def c_double(value: float) -> str:
    """A C double literal that reads back to the same double."""
    text = repr(float(value))
    if text in ("inf", "-inf", "nan"):
        raise ValueError(f"cannot write {text} as a C constant")
    return text if any(c in text for c in ".e") else text + ".0"


def emit_function(f: ca.Function, c_name: str, arg_names: list[str] | None = None,
                  res_names: list[str] | None = None) -> str:
    """C source of one `static void` function: inputs `const double *`, outputs `double *`.

    Matrices are dense, row-major; every output entry is written (structural zeros too).
    """
    if not f.is_a("SXFunction"):
        raise TypeError(f"{f.name()}: only SX functions can be emitted")
    arg_names = arg_names or [f.name_in(i) for i in range(f.n_in())]
    res_names = res_names or [f.name_out(i) for i in range(f.n_out())]
    params = [f"const double *{a}" for a in arg_names] + [f"double *{r}" for r in res_names]
    body: list[str] = []
    dense_index = [_dense_indices(f.sparsity_out(i)) for i in range(f.n_out())]
    for i, name in enumerate(res_names):
        size = f.size1_out(i) * f.size2_out(i)
        if len(dense_index[i]) < size:
            body.append(f"  for (i = 0; i < {size}; ++i) {name}[i] = 0.0;")
    for k in range(f.n_instructions()):
        op, ins, outs = f.instruction_id(k), f.instruction_input(k), f.instruction_output(k)
        if op == ca.OP_CONST:
            body.append(f"  w[{outs[0]}] = {c_double(f.instruction_constant(k))};")
        elif op == ca.OP_INPUT:
            sp = f.sparsity_in(ins[0])
            body.append(f"  w[{outs[0]}] = {arg_names[ins[0]]}[{_dense_indices(sp)[ins[1]]}];")
        elif op == ca.OP_OUTPUT:
            body.append(f"  {res_names[outs[0]]}[{dense_index[outs[0]][outs[1]]}] = w[{ins[0]}];")
        elif op in UNARY:
            body.append(f"  w[{outs[0]}] = {UNARY[op].format(f'w[{ins[0]}]')};")
        elif op in BINARY:
            body.append(f"  w[{outs[0]}] = {BINARY[op].format(f'w[{ins[0]}]', f'w[{ins[1]}]')};")
        else:
            raise NotImplementedError(f"{f.name()}: CasADi operation {op} has no C translation")
    decls = [f"  double w[{max(f.sz_w(), 1)}];"]
    if any(line.lstrip().startswith("for (i") for line in body):
        decls.append("  int i;")
    if f.sz_w() == 0 or not any("w[" in line for line in body):
        decls.append("  (void)w;")
    signature = f"static void {c_name}({', '.join(params)})"
    doc = f"/* {f.name()}: {_shape_doc(f, arg_names, res_names)} */"
    return "\n".join([doc, signature, "{", *decls, *body, "}", ""])


def _dense_indices(sp: ca.Sparsity) -> list[int]:
    """Row-major dense index of each structural nonzero (CasADi stores column-major CCS)."""
    rows, cols = sp.get_triplet()
    return [r * sp.size2() + c for r, c in zip(rows, cols, strict=True)]


def _shape_doc(f: ca.Function, args: list[str], res: list[str]) -> str:
    def shape(sp: ca.Sparsity) -> str:
        return f"{sp.size1()}" if sp.size2() == 1 else f"{sp.size1()}x{sp.size2()}"
    ins = ", ".join(f"{a}[{shape(f.sparsity_in(i))}]" for i, a in enumerate(args))
    outs = ", ".join(f"{r}[{shape(f.sparsity_out(i))}]" for i, r in enumerate(res))
    return f"({ins}) -> ({outs})"
