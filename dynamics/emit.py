"""A backend of :mod:`dynamics.ops` that writes straight-line C while the real
recurrence runs (as the counting backend counts): one recurrence, several outputs.

Every matrix is a 4x4 array of :class:`Sym` entries, every scalar a Sym: a
known constant (``const``), or a C variable (``name``) with ``samples``, its
value on a batch of sample states (computed in float64 alongside the code, so
the fixed-point formats can be chosen from the ranges actually taken). Each
operation turns into one C statement per result entry that is not a constant
or a copy: a sum of products, with zero constants skipped and constant
operands folded (the sparsity of the joint matrices does the rest).

Number formats (``fmt``)
    ``float64``/``float32``: ``double``/``float`` variables; sin and cos by libm
    (``sin``/``sinf``) on the input angle.
    ``fixed``: int32 variables, each with its own number of fraction bits f
    (value = integer · 2^-f), chosen so that ``HEADROOM`` × the largest |value|
    over the samples still fits in 31 bits (f in [F_MIN, F_MAX]). Products are
    formed exactly in int64 (int32 × int32 < 2^62), shifted right into an int64
    accumulator whose format is chosen per statement so that no sum can
    overflow (every term below 2^62 / number of terms) and that has up to
    ``GUARD`` bits more than the result; the accumulator is rounded (half up) to
    the result's format; a result outside ±(2^31 − 1) sets the overflow flag
    the entry point returns (checked without branches). Constants get their own 30-bit
    formats. sin and cos are computed in double at the boundary and rounded to
    Q1.30. Arithmetic right shifts of negative integers are assumed (checked at
    compile time in the generated file).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from dynamics import ops as O

HEADROOM = 4.0  # 2 bits above the largest sampled |value|
GUARD = 8  # accumulator bits beyond the result's
F_MIN, F_MAX = -16, 60  # fraction bits allowed
TRIG_FRAC = 30
TINY = 1e-14  # constants below this are zeros
FORMATS = ("float64", "float32", "fixed")


class Sym:
    """A scalar: a constant (``const`` set), a C variable (``name``, ``samples``,
    ``frac`` fraction bits in fixed point), or the negation of a variable
    (``base``; never written out: the sign moves into the terms that use it)."""

    __slots__ = ("base", "const", "frac", "name", "samples")

    def __init__(self, const: float | None = None, name: str = "", samples: Any = None,
                 frac: int = 0, base: Sym | None = None) -> None:
        self.const, self.name, self.samples, self.frac = const, name, samples, frac
        self.base = base

    @property
    def value(self) -> Any:
        """Its samples (a constant broadcasts)."""
        return self.const if self.const is not None else self.samples


Term = tuple[float, tuple[Sym, ...]]  # coefficient and 0..2 variable factors


def frac_for(magnitude: float, bits: int = 31) -> int:
    """Fraction bits for a value up to ``magnitude`` (with HEADROOM) in ``bits`` bits."""
    if not magnitude > 0 or not math.isfinite(magnitude):
        return F_MAX
    f = math.floor(math.log2((2.0 ** bits - 1) / (HEADROOM * magnitude)))
    return max(F_MIN, min(F_MAX, f))


class EmitOps(O.Ops):
    """Records C statements in ``lines`` while computing ``samples``."""

    name = "emit"

    def __init__(self, fmt: str) -> None:
        self.fmt = fmt
        #: (variable, C statement, the variables it reads), in order
        self.statements: list[tuple[str, str, tuple[str, ...]]] = []
        self.count = 0
        self.ctype = {"float64": "double", "float32": "float", "fixed": "int32_t"}[fmt]
        self.sources: dict[str, str] = {}  # input variable -> its double in the arguments
        self.seen: dict[str, Sym] = {}  # statement -> its variable (common subexpressions)

    @property
    def const_key(self) -> tuple[object, ...]:
        return ("emit",)  # constants are plain Syms, shared by every emitter

    # --- values -------------------------------------------------------------------------
    def _const(self, m: np.ndarray) -> Any:
        """Constants; entries below ``TINY`` (cos 90° = 6e-17 in DH tables) are zeros."""
        out = np.empty(m.shape, dtype=object)
        for idx, x in np.ndenumerate(m):
            out[idx] = Sym(const=0.0 if abs(x) < TINY else float(x))
        return out

    def wrap(self, x: Any) -> Sym:
        return x if isinstance(x, Sym) else Sym(const=float(x))

    def literal(self, c: float) -> str:
        if self.fmt == "float32":
            return f"{np.float32(c)!r}".replace("np.float32(", "").rstrip(")") + "f"
        return repr(float(c))

    def variable(self, expr: str, samples: Any, frac: int = 0,
                 reads: tuple[Sym, ...] = (), name: str = "") -> Sym:
        """Declare a new variable computed by ``expr`` from the variables ``reads``."""
        if not name:
            hit = self.seen.get(expr)
            if hit is not None:  # the same statement again: reuse it
                return hit
            name = f"v{self.count}"
            self.count += 1
        note = f"  /* Q{31 - frac}.{frac} */" if self.fmt == "fixed" else ""
        self.statements.append((name, f"  const {self.ctype} {name} = {expr};{note}",
                                tuple(r.name for r in reads)))
        self.seen[expr] = Sym(name=name, samples=samples, frac=frac)
        return self.seen[expr]

    def lines(self, outputs: list[Sym]) -> list[str]:
        """The statements the ``outputs`` need, in order (dead code dropped)."""
        live = {o.name for o in outputs if o.const is None}
        keep = []
        for name, line, reads in reversed(self.statements):
            if name in live:
                keep.append(line)
                live.update(reads)
        return keep[::-1]

    # --- the one statement kind: a sum of products ---------------------------------------
    def combine(self, terms: list[Term]) -> Sym:
        """Σ coef · factors, folded: a constant, a copy, a negation or a new variable."""
        const, var_terms = 0.0, []
        for c, factors in terms:
            if c == 0.0:
                continue
            if not factors:
                const += c
                continue
            plain = []
            for f in factors:
                if f.base is not None:
                    c, f = -c, f.base
                plain.append(f)
            var_terms.append((c, tuple(plain)))
        if not var_terms:
            return Sym(const=const)
        if const == 0.0 and len(var_terms) == 1 and len(var_terms[0][1]) == 1 \
                and abs(var_terms[0][0]) == 1.0:
            x = var_terms[0][1][0]
            if var_terms[0][0] == 1.0:
                return x
            return Sym(name=x.name, samples=-x.samples, frac=x.frac, base=x)
        samples = const + sum(c * np.prod([f.samples for f in fs], axis=0)
                              for c, fs in var_terms)
        if self.fmt == "fixed":
            return self._fixed(const, var_terms, samples)
        parts = [self._float_term(c, fs) for c, fs in var_terms]
        if const:
            parts.append(self.literal(const))
        return self.variable(" + ".join(parts).replace("+ -", "- "), samples,
                             reads=tuple(f for _, fs in var_terms for f in fs))

    def _float_term(self, c: float, fs: tuple[Sym, ...]) -> str:
        names = "*".join(f.name for f in fs)
        if c == 1.0:
            return names
        if c == -1.0:
            return f"-{names}"
        return f"{self.literal(c)}*{names}"

    def _fixed(self, const: float, terms: list[Term], samples: Any) -> Sym:
        frac = frac_for(float(np.max(np.abs(samples))))
        raw: list[tuple[str, int, int]] = []  # (int64 expression, its frac, bits bound)
        reads: list[Sym] = []
        for c, fs in terms:
            if len(fs) == 2 and abs(c) != 1.0:  # c·x·y: materialise c·x first
                fs = (self.combine([(c, fs[:1])]), fs[1])
                c = 1.0
            reads += fs
            sign = "-" if c < 0 else ""
            if abs(c) == 1.0:
                if len(fs) == 1:
                    raw.append((f"{sign}(int64_t){fs[0].name}", fs[0].frac, 31))
                else:
                    raw.append((f"{sign}(int64_t){fs[0].name}*{fs[1].name}",
                                fs[0].frac + fs[1].frac, 62))
            else:
                fc = frac_for(abs(c), 31) + int(math.log2(HEADROOM))
                ci = round(c * 2.0 ** fc)
                raw.append((f"(int64_t){ci}*{fs[0].name}", fc + fs[0].frac, 62))
        lead = math.ceil(math.log2(len(raw) + (1 if const else 0)))
        acc = min(frac + GUARD, min(f - b for _, f, b in raw) + 62 - lead)
        parts = []
        for expr, f, _ in raw:
            shift = f - acc
            if shift >= 63:
                continue  # below the accumulator's resolution
            parts.append(f"({expr} >> {shift})" if shift > 0 else
                         f"({expr} * {1 << -shift})" if shift < 0 else f"({expr})")
        if const:
            parts.append(f"{round(const * 2.0 ** acc)}LL")
        body = " + ".join(parts) if parts else "0"
        return self.variable(f"pp_q({body}, {acc - frac}, &ovf)", samples, frac,
                             reads=tuple(reads))

    # --- ops primitives -----------------------------------------------------------------
    @staticmethod
    def prod(x: Sym, y: Sym, coef: float = 1.0) -> Term:
        if x.const is not None and y.const is not None:
            return (coef * x.const * y.const, ())
        if x.const is not None:
            return (coef * x.const, (y,))
        if y.const is not None:
            return (coef * y.const, (x,))
        return (coef, (x, y))

    @staticmethod
    def single(x: Sym, coef: float = 1.0) -> Term:
        return (coef * x.const, ()) if x.const is not None else (coef, (x,))

    def _entrywise(self, fn: Any) -> Any:
        out = np.empty((4, 4), dtype=object)
        for i in range(4):
            for j in range(4):
                out[i, j] = self.combine(fn(i, j))
        return out

    def _mul(self, a: Any, b: Any) -> Any:
        return self._entrywise(lambda i, j: [self.prod(a[i, k], b[k, j]) for k in range(4)])

    def _add(self, a: Any, b: Any) -> Any:
        return self._entrywise(lambda i, j: [self.single(a[i, j]), self.single(b[i, j])])

    def _sub(self, a: Any, b: Any) -> Any:
        return self._entrywise(lambda i, j: [self.single(a[i, j]),
                                             self.single(b[i, j], -1.0)])

    def _scale(self, s: Any, a: Any) -> Any:
        s = self.wrap(s)
        return self._entrywise(lambda i, j: [self.prod(s, a[i, j])])

    def _trace(self, a: Any, b: Any) -> Any:
        return self.combine([self.prod(a[i, j], b[i, j]) for i in range(4) for j in range(4)])

    def _smul(self, a: Any, b: Any) -> Any:
        return self.combine([self.prod(self.wrap(a), self.wrap(b))])

    def _sadd(self, a: Any, b: Any) -> Any:
        return self.combine([self.single(self.wrap(a)), self.single(self.wrap(b))])

    def _ssub(self, a: Any, b: Any) -> Any:
        first = [] if a is O.ZERO else [self.single(self.wrap(a))]
        return self.combine([*first, self.single(self.wrap(b), -1.0)])

    def transform(self, c0: Any, cs: Any, s: Any, cc: Any, c: Any) -> Any:
        def terms(i: int, j: int) -> list[Term]:
            out: list[Term] = [] if c0 is O.ZERO else [self.single(c0[i, j])]
            for m, x in ((cs, s), (cc, c)):
                if m is not O.ZERO and x is not O.ZERO:
                    out.append(self.prod(m[i, j], self.wrap(x)))
            return out
        return self._entrywise(terms)

    def _trig(self, x: Sym, fn: str) -> Sym:
        samples = getattr(np, fn)(x.samples)
        if self.fmt == "fixed":  # in double, from the input array itself
            src = self.sources.get(x.name, x.name)
            return self.variable(f"pp_trig({fn}({src}), &ovf)", samples, TRIG_FRAC)
        if self.fmt == "float32":
            return self.variable(f"{fn}f({x.name})", samples, reads=(x,))
        return self.variable(f"{fn}({x.name})", samples, reads=(x,))

    def sin(self, x: Any) -> Any:
        return self._trig(x, "sin")

    def cos(self, x: Any) -> Any:
        return self._trig(x, "cos")
