r"""Emulation bound of Chapter 5: conditions (5.5)-(5.8) with LMI (5.9), and the binary search of Remark 5.6.

Theorem 5.4: the nested saturation u = -Sigma2(y2(t - D) + Sigma1(y1(t - D))) (5.4) keeps (5.1) globally
asymptotically stable for every D with

    (5.5)  eps D < 1
    (5.6)  eps D^2 M2 + sqrt3 D M2 + sqrt3 M1 <= (1 - eps D) L2 / 2
    (5.7)  sqrt3 M1 <= L2 / 2
    (5.8)  eps D (eps D^2 L2/2 + sqrt3 D^2 M2 + D M1) + (eps D^2 L2/2 + sqrt3 D^2 M2 + sqrt3 D M1) <= (1 - eps D) L1 / 2
    (5.9)  the LMI of the linear region, i.e. D < 3 / (11 + 5 eps) (orchestrator.analysis.lmi, closed form)

where eps = sup |psi_dot| and M_i, L_i are the bound and the linear range of sigma_i. Remark 5.6 takes M = L.
Every left side increases and every right side decreases with D, so the admissible delays form an interval
[0, D_max) and a bisection on D finds D_max:

* with M1 given (Table 5.1: M2 = 5.0, M1 = 0.72) the test is (5.5)-(5.9) at that M1 (:func:`emulation_bound`);
* without M1 (Remark 5.6: "the termination condition is the existence of M1 > 0") the test is whether some
  M1 > 0 satisfies (5.6)-(5.8). With L1 = M1, (5.8) reads M1 a(D) >= c(D) with
      a(D) = (1 - eps D)/2 - eps D^2 - sqrt3 D,
      c(D) = eps^2 D^3 L2/2 + sqrt3 eps D^3 M2 + eps D^2 L2/2 + sqrt3 D^2 M2,
  and (5.6), (5.7) bound M1 from above, so M1 exists iff a > 0 and c/a <= min((5.6), (5.7) upper bounds)
  (:func:`m1_interval`). For L2 = M2 the (5.6) bound is M2 a(D)/sqrt3, the conditions are homogeneous in
  (M1, M2), and D_max does not depend on M2: at eps = 0 it is 1/(4 sqrt3) = 0.14434 s with M1/M2 = 1/(4 sqrt3),
  i.e. M1 = 0.7217 for M2 = 5 -- Table 5.1's M1 = 0.72 is this optimum, and "the most tolerant delay is 0.14 s"
  (Section 5.4) is the eps = 0 value: 0.14423 s with M1 = 0.72 ((5.8) binds). At eps = 0.1 it is 0.13952 s
  with M1 = 0.72 ((5.6) binds) and 0.14024 s with M1 chosen (0.7162).

The binary search runs over [0, D_max of (5.9)], as Remark 5.6 says.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field

from orchestrator.errors import UserError
from orchestrator.analysis.lmi import chapter5_closed_form

SQRT3 = math.sqrt(3.0)


@dataclass
class Condition:
    name: str
    lhs: float
    rhs: float
    strict: bool = False

    @property
    def holds(self) -> bool:
        return self.lhs < self.rhs if self.strict else self.lhs <= self.rhs

    def to_dict(self) -> dict:
        return {"name": self.name, "lhs": self.lhs, "rhs": self.rhs, "strict": self.strict, "holds": self.holds}


@dataclass
class EmulationResult:
    d_max: float
    epsilon: float
    M2: float
    L2: float
    M1: float | None          # given, or the M1 that admits the largest delay (chosen)
    L1: float | None
    m1_chosen: bool
    m1_range: tuple[float, float] | None   # admissible M1 at d_max (when M1 is chosen)
    lmi_bound: float          # D_max of (5.9)
    binding: list[str]        # the conditions that limit d_max
    iterations: int
    conditions: list[Condition] = field(default_factory=list)   # at d_max
    method: str = "binary search (Remark 5.6)"

    def to_dict(self) -> dict:
        return {"d_max": self.d_max, "epsilon": self.epsilon, "M2": self.M2, "L2": self.L2, "M1": self.M1,
                "L1": self.L1, "m1_chosen": self.m1_chosen,
                "m1_range": list(self.m1_range) if self.m1_range else None, "lmi_bound_5_9": self.lmi_bound,
                "binding": self.binding, "iterations": self.iterations, "method": self.method,
                "conditions_at_d_max": [c.to_dict() for c in self.conditions]}

    def to_json(self, indent: int | None = 2) -> str:
        return json.dumps(self.to_dict(), indent=indent)


def _validate(eps, M2, L2, M1=None, L1=None):
    for name, v in (("epsilon", eps), ("M2", M2), ("L2", L2)) + ((("M1", M1),) if M1 is not None else ()) + (
            (("L1", L1),) if L1 is not None else ()):
        if not (math.isfinite(v) and v >= 0):
            raise UserError(f"emulation: {name} must be finite and >= 0, got {v}")
    if M2 <= 0 or L2 <= 0:
        raise UserError(f"emulation: M2 and L2 must be positive, got M2 = {M2}, L2 = {L2}")
    if L2 > M2:
        raise UserError(f"emulation: the linear range L2 = {L2} cannot exceed the bound M2 = {M2}")
    if M1 is not None and L1 is not None and L1 > M1:
        raise UserError(f"emulation: the linear range L1 = {L1} cannot exceed the bound M1 = {M1}")


def conditions(D: float, eps: float, M2: float, M1: float, L2: float | None = None, L1: float | None = None,
               lmi_bound: float | None = None) -> list[Condition]:
    """(5.5)-(5.9) at delay D (L = M unless given; (5.9) as D <= its D_max)."""
    L2 = M2 if L2 is None else L2
    L1 = M1 if L1 is None else L1
    ed = eps * D
    inner = eps * D * D * L2 / 2 + SQRT3 * D * D * M2
    out = [
        Condition("(5.5)", ed, 1.0, strict=True),
        Condition("(5.6)", eps * D * D * M2 + SQRT3 * D * M2 + SQRT3 * M1, (1 - ed) * L2 / 2),
        Condition("(5.7)", SQRT3 * M1, L2 / 2),
        Condition("(5.8)", ed * (inner + D * M1) + inner + SQRT3 * D * M1, (1 - ed) * L1 / 2),
        Condition("(5.9)", D, chapter5_closed_form(eps) if lmi_bound is None else lmi_bound),
    ]
    return out


def m1_interval(D: float, eps: float, M2: float, L2: float | None = None) -> tuple[float, float] | None:
    """The M1 > 0 (with L1 = M1) that satisfy (5.6)-(5.8) at D, as [low, high], or None (module text)."""
    L2 = M2 if L2 is None else L2
    if eps * D >= 1:
        return None
    a = (1 - eps * D) / 2 - eps * D * D - SQRT3 * D
    c = eps ** 2 * D ** 3 * L2 / 2 + SQRT3 * eps * D ** 3 * M2 + eps * D * D * L2 / 2 + SQRT3 * D * D * M2
    upper = min(((1 - eps * D) * L2 / 2 - eps * D * D * M2 - SQRT3 * D * M2) / SQRT3, L2 / (2 * SQRT3))
    if a <= 0 or upper <= 0:
        return None
    lower = c / a
    if lower > upper:
        return None
    return (lower, upper)


def emulation_bound(eps: float = 0.0, M2: float = 5.0, M1: float | None = None, L2: float | None = None,
                    L1: float | None = None, tol: float = 1e-12, lmi_bound: float | None = None) -> EmulationResult:
    """Largest D satisfying (5.5)-(5.9) by the binary search of Remark 5.6 over [0, D_max(5.9)]; without M1 the
    test is the existence of an M1 > 0 (with L1 = M1)."""
    L2 = M2 if L2 is None else float(L2)
    _validate(eps, M2, L2, M1, L1)
    top = chapter5_closed_form(eps) if lmi_bound is None else float(lmi_bound)
    if M1 is None and L1 is not None:
        raise UserError("emulation: L1 without M1: when M1 is chosen, Remark 5.6's L1 = M1 is used")

    def ok(D):
        if M1 is None:
            return m1_interval(D, eps, M2, L2) is not None
        return all(c.holds for c in conditions(D, eps, M2, M1, L2, L1, top)[:4])

    if not ok(0.0):
        raise UserError(f"emulation: no delay at all satisfies (5.5)-(5.8) with M2 = {M2}, L2 = {L2}"
                        + (f", M1 = {M1}: (5.6)/(5.7) need sqrt3 M1 <= L2/2 = {L2 / 2:g}" if M1 is not None else ""))
    lo, hi, it = 0.0, top, 0
    if ok(hi):
        lo = hi
    else:
        while hi - lo > tol * max(1.0, hi):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if ok(mid) else (lo, mid)
            it += 1
    D = lo
    if M1 is None:
        rng = m1_interval(D, eps, M2, L2)
        m1 = 0.5 * (rng[0] + rng[1]) if rng else None
        conds = conditions(D, eps, M2, m1, L2, None, top) if m1 is not None else []
    else:
        rng, m1 = None, float(M1)
        conds = conditions(D, eps, M2, m1, L2, L1, top)
    # the conditions that stop the search just above D
    step = max(1e-9, 10 * tol) * max(1.0, D)
    if D >= top:
        binding = ["(5.9)"]
    elif M1 is None:
        binding = ["existence of M1 ((5.6) and (5.8))"]
    else:
        binding = [c.name for c in conditions(D + step, eps, M2, m1, L2, L1, top)[:4] if not c.holds]
    return EmulationResult(d_max=D, epsilon=float(eps), M2=float(M2), L2=L2, M1=m1,
                           L1=(None if M1 is None and m1 is None else (m1 if L1 is None else float(L1))),
                           m1_chosen=M1 is None, m1_range=rng, lmi_bound=top, binding=binding, iterations=it,
                           conditions=conds)
