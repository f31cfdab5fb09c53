"""A small printer: CasADi SX algorithm -> straight-line C99 or numpy statements.

CasADi sorts an SX function into a sequence of instructions on a work vector (common
subexpressions shared, work slots reused). This module prints that sequence, instruction by
instruction, as C99 (scalars ``w0, w1, ...``) or numpy (arrays, elementwise), so both backends
execute the same operations in the same order. The statements are handed to the Jinja2
templates, which hold the layout.
"""

import dataclasses

import casadi as ca

_BINARY = {
    ca.OP_ADD: "({a} + {b})", ca.OP_SUB: "({a} - {b})",
    ca.OP_MUL: "({a} * {b})", ca.OP_DIV: "({a} / {b})",
}
_UNARY_C = {
    ca.OP_NEG: "(-{a})", ca.OP_SQ: "({a} * {a})", ca.OP_TWICE: "(2.0 * {a})",
    ca.OP_SQRT: "sqrt({a})", ca.OP_SIN: "sin({a})", ca.OP_COS: "cos({a})",
    ca.OP_TAN: "tan({a})", ca.OP_INV: "(1.0 / {a})", ca.OP_FABS: "fabs({a})",
    ca.OP_EXP: "exp({a})", ca.OP_LOG: "log({a})", ca.OP_ASSIGN: "{a}",
    ca.OP_ATAN: "atan({a})", ca.OP_ASIN: "asin({a})", ca.OP_ACOS: "acos({a})",
}
_UNARY_NP = {
    ca.OP_NEG: "(-{a})", ca.OP_SQ: "({a} * {a})", ca.OP_TWICE: "(2.0 * {a})",
    ca.OP_SQRT: "np.sqrt({a})", ca.OP_SIN: "np.sin({a})", ca.OP_COS: "np.cos({a})",
    ca.OP_TAN: "np.tan({a})", ca.OP_INV: "(1.0 / {a})", ca.OP_FABS: "np.abs({a})",
    ca.OP_EXP: "np.exp({a})", ca.OP_LOG: "np.log({a})", ca.OP_ASSIGN: "{a}",
    ca.OP_ATAN: "np.arctan({a})", ca.OP_ASIN: "np.arcsin({a})", ca.OP_ACOS: "np.arccos({a})",
}
_POW = {ca.OP_POW, ca.OP_CONSTPOW}


def _const(value):
    text = repr(float(value))
    if text in ("inf", "-inf", "nan"):
        raise ValueError(f"non-finite constant {text} in generated code")
    return text


@dataclasses.dataclass
class Program:
    """A printed SX function: its statements and sizes, ready for a template."""

    name: str
    n_work: int
    input_sizes: list
    output_sizes: list
    input_names: list
    output_names: list
    statements: list


def print_function(fn, backend, inputs=None, outputs=None, work="w{k}"):
    """Print CasADi Function ``fn`` for ``backend`` ('c' or 'numpy').

    ``inputs[i]`` / ``outputs[i]`` give the expression used to read input i's element k and to
    write output i's element k, as format strings with ``{k}``; defaults: ``in{i}[{k}]`` and
    ``out{i}[{k}]``. ``work``: work slot k (default the scalar ``w{k}``; ``w[{k}]`` an array).
    """
    if backend not in ("c", "numpy"):
        raise ValueError(backend)
    unary = _UNARY_C if backend == "c" else _UNARY_NP
    pw = "pow({a}, {b})" if backend == "c" else "np.power({a}, {b})"
    atan2 = "atan2({a}, {b})" if backend == "c" else "np.arctan2({a}, {b})"
    n_in, n_out = fn.n_in(), fn.n_out()
    inputs = inputs or [f"in{i}[{{k}}]" for i in range(n_in)]
    outputs = outputs or [f"out{i}[{{k}}]" for i in range(n_out)]
    for i in range(n_in):
        if not fn.sparsity_in(i).is_dense():
            raise ValueError("inputs must be dense")
    for i in range(n_out):
        if not fn.sparsity_out(i).is_dense():
            raise ValueError("outputs must be dense (use casadi.densify)")
    lines = []
    for k in range(fn.n_instructions()):
        op = fn.instruction_id(k)
        i_in = fn.instruction_input(k)
        i_out = fn.instruction_output(k)
        out = work.format(k=i_out[0])
        args = [work.format(k=j) for j in i_in[:2]]
        if op == ca.OP_INPUT:
            lines.append(f"{out} = {inputs[i_in[0]].format(k=i_in[1])}")
        elif op == ca.OP_OUTPUT:
            lines.append(f"{outputs[i_out[0]].format(k=i_out[1])} = {args[0]}")
        elif op == ca.OP_CONST:
            lines.append(f"{out} = {_const(fn.instruction_constant(k))}")
        elif op in _BINARY:
            lines.append(f"{out} = " + _BINARY[op].format(a=args[0], b=args[1]))
        elif op in _POW:
            lines.append(f"{out} = " + pw.format(a=args[0], b=args[1]))
        elif op == ca.OP_ATAN2:
            lines.append(f"{out} = " + atan2.format(a=args[0], b=args[1]))
        elif op in unary:
            lines.append(f"{out} = " + unary[op].format(a=args[0]))
        else:
            raise NotImplementedError(f"CasADi operation {op} in {fn.name()}")
    return Program(
        name=fn.name(), n_work=fn.sz_w(),
        input_sizes=[fn.nnz_in(i) for i in range(n_in)],
        output_sizes=[fn.nnz_out(i) for i in range(n_out)],
        input_names=[fn.name_in(i) for i in range(n_in)],
        output_names=[fn.name_out(i) for i in range(n_out)],
        statements=lines,
    )


def program(fn, backend, doc, inputs=None, outputs=None, work="w{k}"):
    """Print CasADi Function ``fn`` for a template (the C kernels are laid out by the macro in
    templates/c/kernel.j2).

    C reads ``in<i>[k]`` and writes ``out<i>[k]``; ``c_parameters`` is the kernel's parameter
    list and ``void_inputs`` the inputs its statements never read (cast to void, for -Wextra);
    ``work`` as :func:`print_function`'s. numpy reads ``inputs[i]`` and writes ``outputs[i]``
    (format strings with ``{k}``; default ``p[{k}]`` and ``out[{k}]``)."""
    if backend == "c":
        prog = print_function(fn, "c", work=work)
        prog.c_parameters = ([f"const double *restrict in{i}" for i in range(fn.n_in())]
                             + [f"double *restrict out{i}" for i in range(fn.n_out())])
        prog.void_inputs = [f"in{i}" for i in range(fn.n_in())
                            if not any(f"in{i}[" in s for s in prog.statements)]
    else:
        prog = print_function(fn, "numpy", inputs=inputs or ["p[{k}]"],
                              outputs=outputs or ["out[{k}]"])
    prog.doc = doc
    prog.work_declaration = ", ".join(f"w{k}" for k in range(max(prog.n_work, 1)))
    prog.n_instructions = fn.n_instructions()
    return prog
