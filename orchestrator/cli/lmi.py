"""``orchestrator lmi ...``: the delay analysis of Chapters 4 and 5 on the command line; every command prints JSON.

The commands, their options, examples and exit codes are in the parsers ``register`` builds (``orchestrator lmi
COMMAND --help``, docs/reference/cli.md), the one place they are written. The gain --write-params writes is the
matrix parameter ``Ke`` (n x n, predictor (4.14a)) or ``Ke_tilde`` (m x n, forms (4.21)/(4.23)/(4.30)). Bad input
raises :class:`orchestrator.errors.UserError` to the caller's handler.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path

from orchestrator.cli.help import BAD_INPUT, CTRL_C, command, paragraph
from orchestrator.errors import UserError, did_you_mean

_SOLVER_CHOICES = ("CLARABEL", "SCS")


#: the LMI commands: feasible or not (the solver's status is in the JSON)
LMI_EXIT_CODES = [(0, "feasible: the bound is in the JSON (and the gain written, with --write-params)"),
                  (1, "infeasible, or the solver failed (the JSON's status says which)"), (2, BAD_INPUT),
                  ("130", CTRL_C)]
#: the commands that compute a number whatever it is
VALUE_EXIT_CODES = [(0, "computed: the JSON gives the bound or margin (or says none was found)"), (2, BAD_INPUT),
                    ("130", CTRL_C)]
SCENARIO = "scenarios/chapter4/section_4_5_1_known_delay_predictor.yaml"


def register(subparsers) -> argparse.ArgumentParser:
    """Add the ``lmi`` command (with its sub-commands) to an argparse sub-parser collection."""
    lmi = subparsers.add_parser("lmi", help="delay bounds: LMIs (4.19), (4.29), (4.38), (5.9), the emulation "
                                            "conditions (5.5)-(5.8) and exact frequency-domain delay margins (JSON)",
                                **command("Delay analysis of Chapters 4 and 5: the largest delay the LMIs (4.19), "
                                          "(4.29) and (4.38) (as corrected) and (5.9) certify, the emulation "
                                          "conditions (5.5)-(5.8), and exact frequency-domain delay margins of "
                                          "linear loops. Every command prints JSON; 'orchestrator lmi COMMAND "
                                          "--help' describes each.",
                                          ["orchestrator lmi known-delay --epsilon 0.1",
                                           "orchestrator lmi margin --npsi 2 3",
                                           "orchestrator lmi check-thesis-gains"], LMI_EXIT_CODES))
    sub = lmi.add_subparsers(dest="lmi_command", required=True, metavar="COMMAND")

    def common(p, eps_default=0.1):
        p.add_argument("--epsilon", type=float, default=eps_default,
                       help=f"bound on |psi_dot| (chi of (4.11)) [rad/s] (default {eps_default})")
        p.add_argument("--solver", type=str.upper, choices=_SOLVER_CHOICES, default="CLARABEL",
                       help="SDP solver (default CLARABEL)")
        p.add_argument("--no-cross-check", dest="cross_check", action="store_false",
                       help="skip the exact frequency-domain margins of the LMI's linear error systems")

    def write_opts(p, name):
        g = p.add_argument_group("writing the gain into a scenario copy", paragraph(
            f"The three together copy SCENARIO to NEW_SCENARIO (refused if it exists; the original is not "
            f"touched) with the gain as the matrix parameter {name} of component NAME, a list of lists."))
        g.add_argument("--write-params", type=Path, metavar="SCENARIO", help="scenario YAML to copy")
        g.add_argument("--component", metavar="NAME", help="the component that receives the gain")
        g.add_argument("--out", type=Path, metavar="NEW_SCENARIO", help="path of the copy (must not exist)")
        p.set_defaults(gain_name=name)

    k = sub.add_parser("known-delay", help="(4.19): the largest D over K_e (predictor (4.14a))", **command(
        "LMI (4.19): the largest known delay D for which a predictor gain K_e of (4.14a) makes the prediction "
        "error converge, with that gain; --write-params copies a scenario with it as the Predictor's Ke.",
        ["orchestrator lmi known-delay --epsilon 0.1",
         f"orchestrator lmi known-delay --coordinates sum --write-params {SCENARIO} --component pred "
         "--out scenarios/mine/predictor_lmi_gain.yaml"], LMI_EXIT_CODES))
    common(k)
    k.add_argument("--coordinates", choices=("pv", "sum"), default="pv", help="(4.43) x = [p; v] (default) or "
                                                                             "(4.44) x = [p + v; v]")
    write_opts(k, "Ke")

    u = sub.add_parser("unknown-lambda", help="(4.29), corrected: the largest D over K~_e, lambda in a range "
                                              "(visual servoing, Section 4.4.2)", **command(
        "LMI (4.29), corrected: the largest delay D for which a gain K~_e stabilises the visual-servoing "
        "predictor for every lambda in [--lambda-min, --lambda-max] (Section 4.4.2).",
        ["orchestrator lmi unknown-lambda", "orchestrator lmi unknown-lambda --lambda-min 0.9 --lambda-max 1.1 "
                                            "--cross-term vertices"], LMI_EXIT_CODES))
    common(u)
    u.add_argument("--lambda-min", type=float, default=0.95,
                   help="smallest lambda (the unknown scale of the image features) (default 0.95)")
    u.add_argument("--lambda-max", type=float, default=1.05, help="largest lambda (default 1.05)")
    u.add_argument("--lambda-hat", type=float, help="the predictor's estimate (default the midpoint lambda*)")
    u.add_argument("--K", type=float, nargs=2, default=[2.0, -1.0], metavar=("K1", "K2"),
                   help="K = [K1 I, K2 I] in x = [q - v; v] (default 2 -1, Section 4.5.2)")
    u.add_argument("--cross-term", choices=("symmetric", "vertices"), default="symmetric",
                   help="lambda step: the thesis' bound with lambda_max(sym A1) (default) or both vertices")
    write_opts(u, "Ke_tilde")

    d = sub.add_parser("unknown-delay", help="(4.38), corrected: feasibility for D in [D0 - dD, D0 + dD], or "
                                             "the largest dD (coordinates (4.44))", **command(
        "LMI (4.38), corrected, in the coordinates (4.44): with --delta-d, whether a gain K~_e stabilises every "
        "delay in [D0 - dD, D0 + dD]; without it, the largest such dD.",
        ["orchestrator lmi unknown-delay --d0 0.18", "orchestrator lmi unknown-delay --d0 0.18 --delta-d 0.02 "
                                                     "--kp 2 --kv 4"], LMI_EXIT_CODES))
    common(d)
    d.add_argument("--d0", type=float, required=True, help="delay estimate D0 [s]")
    d.add_argument("--delta-d", type=float, help="Delta D [s]: check feasibility (omit: the largest Delta D)")
    d.add_argument("--kp", type=float, default=2.0, help="u = -kp p - kv v (default 2, Section 4.5.1)")
    d.add_argument("--kv", type=float, default=3.0, help="(default 3; Section 4.6 uses 4)")
    write_opts(d, "Ke_tilde")

    c = sub.add_parser("chapter5", help="(5.9): the largest D of the linear region (solver, closed form, "
                                        "bisection)", **command(
        "LMI (5.9): the largest delay D in the linear region of the saturated loop of Chapter 5, from the SDP "
        "solver, the closed form and a bisection, side by side.",
        ["orchestrator lmi chapter5", "orchestrator lmi chapter5 --epsilon 0 --solver SCS"], LMI_EXIT_CODES))
    common(c)

    e = sub.add_parser("emulation", help="(5.5)-(5.9): the largest D by the binary search of Remark 5.6",
                       **command("The emulation conditions (5.5)-(5.8) with (5.9): the largest delay D they "
                                 "admit, by the binary search of Remark 5.6 (choosing M1 when it is not given).",
                                 ["orchestrator lmi emulation", "orchestrator lmi emulation --m2 5.0 --m1 0.72"],
                                 VALUE_EXIT_CODES))
    e.add_argument("--epsilon", type=float, default=0.0, help="bound on |psi_dot| [rad/s] (default 0)")
    e.add_argument("--m2", type=float, default=5.0, help="M2 (Table 5.1: 5.0)")
    e.add_argument("--m1", type=float, help="M1 (Table 5.1: 0.72); omitted: choose M1 (Remark 5.6)")
    e.add_argument("--l2", type=float, help="linear range L2 (default M2, Remark 5.6)")
    e.add_argument("--l1", type=float, help="linear range L1 (default M1)")

    m = sub.add_parser("margin", help="exact delay margin of a linear loop (crossing frequencies, Section 4.2.2)",
                       **command("The exact delay margin of a linear time-delay loop from its imaginary-axis "
                                 "crossings (Section 4.2.2): a scalar system, a transfer function, a state-space "
                                 "pair (A, A_d) or the N^psi outer loop (4.42); state-space margins are checked "
                                 "by the rightmost root just below and above the margin.",
                                 ["orchestrator lmi margin", "orchestrator lmi margin --npsi 2 3",
                                  "orchestrator lmi margin --A '[[0, 1], [0, 0]]' --Ad '[[0, 0], [-2, -3]]'",
                                  "orchestrator lmi margin --num 1 --den 1 1 0"], VALUE_EXIT_CODES))
    grp = m.add_mutually_exclusive_group()
    grp.add_argument("--scalar", type=float, nargs=2, metavar=("A", "B"),
                     help="x' = A x + B x(t - D) (default: (4.3), A = -1, B = -2)")
    grp.add_argument("--num", type=float, nargs="+", help="loop numerator N(s), descending powers (with --den): "
                                                          "characteristic den + num e^{-Ds}")
    grp.add_argument("--A", dest="A", metavar="MATRIX", help="state space x' = A x + Ad x(t - D): A as YAML, "
                                                             "e.g. '[[-1]]' (with --Ad)")
    grp.add_argument("--npsi", type=float, nargs=2, metavar=("KP", "KV"),
                     help="the N^psi outer loop (4.42) with u = -KP p - KV v measured D late (Figure 4.4: 2 3)")
    m.add_argument("--den", type=float, nargs="+", help="loop denominator M(s), descending powers")
    m.add_argument("--Ad", dest="Ad", metavar="MATRIX", help="A_d as YAML")
    m.add_argument("--psi-dot", type=float, default=0.0, help="constant yaw rate for --npsi [rad/s]")
    m.add_argument("--method", choices=("pencil", "sweep"), default="pencil",
                   help="state-space method (default pencil)")

    t = sub.add_parser("check-thesis-gains", help="the printed K_e / K~_e of Sections 4.5.1, 4.5.2, 4.6 in the "
                                                  "corrected LMIs", **command(
        "Check the gains K_e and K~_e printed in Sections 4.5.1, 4.5.2 and 4.6 against the corrected LMIs: "
        "whether each is feasible for the delay the thesis uses it with.",
        ["orchestrator lmi check-thesis-gains", "orchestrator lmi check-thesis-gains --epsilon 0"],
        [(0, "every printed gain is feasible"), (1, "a printed gain is infeasible (the JSON says which)"),
         (2, BAD_INPUT), ("130", CTRL_C)]))
    t.add_argument("--epsilon", type=float, default=0.1,
                   help="bound on |psi_dot| (chi of (4.11)) [rad/s] the gains are checked for (default 0.1)")
    return lmi


def run(args) -> int:
    """Dispatch ``orchestrator lmi COMMAND``; prints JSON; returns the exit code (UserError propagates)."""
    handlers = {"known-delay": _known_delay, "unknown-lambda": _unknown_lambda, "unknown-delay": _unknown_delay,
                "chapter5": _chapter5, "emulation": _emulation, "margin": _margin,
                "check-thesis-gains": _check_gains}
    name = getattr(args, "lmi_command", None)
    if name not in handlers:
        raise UserError(f"lmi: unknown command {name!r}{did_you_mean(str(name), handlers)}; commands: "
                        f"{', '.join(handlers)}")
    return handlers[name](args)


def _emit(obj) -> None:
    print(json.dumps(obj, indent=2, default=_default))


def _default(o):
    import numpy as np

    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, (np.floating, np.integer, np.bool_)):
        return o.item()
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")


def _finish(result, args, command: str) -> int:
    out = result.to_dict()
    if getattr(args, "cross_check", False) and result.bound is not None:
        out["cross_check"] = result.cross_check()
    if getattr(args, "write_params", None) is not None or getattr(args, "out", None) is not None \
            or getattr(args, "component", None) is not None:
        if not result.feasible or args.gain_name not in result.gains:
            raise UserError(f"lmi {command}: no feasible gain to write (status {result.status})")
        out["written"] = write_gain_scenario(args.write_params, args.component, args.out, args.gain_name,
                                             result.gains[args.gain_name], coordinates=result.model.coordinates,
                                             provenance=_provenance(result, command))
    _emit(out)
    return 0 if result.feasible else 1


def _provenance(result, command: str) -> str:
    b = result.bound
    return (f"orchestrator lmi {command}: LMI {result.lmi}, {result.bound_name} = "
            f"{b:.6g} s, solver {result.solver} ({result.status}), coordinates {result.model.coordinates}, "
            f"parameters {json.dumps(_short(result.parameters), default=_default)}")


def _short(params: dict) -> dict:
    return {k: v for k, v in params.items() if k != "K"}


def _known_delay(args) -> int:
    from orchestrator.analysis.lmi import known_delay_lmi, motion_model

    return _finish(known_delay_lmi(args.epsilon, motion_model(args.coordinates), args.solver), args, "known-delay")


def _unknown_lambda(args) -> int:
    import numpy as np

    from orchestrator.analysis.lmi import unknown_lambda_lmi

    K = np.hstack([args.K[0] * np.eye(3), args.K[1] * np.eye(3)])
    r = unknown_lambda_lmi(args.epsilon, args.lambda_min, args.lambda_max, K, args.lambda_hat,
                           cross_term=args.cross_term, solver=args.solver)
    return _finish(r, args, "unknown-lambda")


def _unknown_delay(args) -> int:
    from orchestrator.analysis.lmi import pv_gain_to_sum, unknown_delay_lmi

    r = unknown_delay_lmi(args.d0, args.delta_d, args.epsilon, pv_gain_to_sum(args.kp, args.kv),
                          solver=args.solver)
    return _finish(r, args, "unknown-delay")


def _chapter5(args) -> int:
    from orchestrator.analysis.lmi import chapter5_bisection, chapter5_closed_form, chapter5_lmi

    r = chapter5_lmi(args.epsilon, args.solver)
    out = r.to_dict()
    out["closed_form"] = chapter5_closed_form(args.epsilon)
    out["bisection"] = chapter5_bisection(args.epsilon)
    if args.cross_check and r.bound is not None:
        out["cross_check"] = r.cross_check()
    _emit(out)
    return 0 if r.feasible else 1


def _emulation(args) -> int:
    from orchestrator.analysis.emulation import emulation_bound

    _emit(emulation_bound(args.epsilon, args.m2, args.m1, args.l2, args.l1).to_dict())
    return 0


def _matrix(text: str, flag: str):
    import numpy as np
    import yaml

    try:
        value = yaml.safe_load(text)
        M = np.atleast_2d(np.asarray(value, dtype=float))
    except (yaml.YAMLError, ValueError, TypeError) as exc:
        raise UserError(f"lmi margin: {flag} {text!r} is not a matrix (a YAML list of lists such as "
                        f"'[[0, 1], [-2, -3]]'): {exc}") from None
    return M


def _margin(args) -> int:
    from orchestrator.analysis import frequency

    if args.num is not None or args.den is not None:
        if args.num is None or args.den is None:
            raise UserError("lmi margin: --num and --den go together")
        r, system = frequency.transfer_function_margin(args.num, args.den), {"num": args.num, "den": args.den}
        A = Ad = None
    elif args.A is not None or args.Ad is not None:
        if args.A is None or args.Ad is None:
            raise UserError("lmi margin: --A and --Ad go together")
        A, Ad = _matrix(args.A, "--A"), _matrix(args.Ad, "--Ad")
        r, system = frequency.state_space_margin(A, Ad, method=args.method), {"A": A, "Ad": Ad}
    elif args.npsi is not None:
        A, Ad = frequency.npsi_linear_loop(args.npsi, args.psi_dot)
        r = frequency.state_space_margin(A, Ad, method=args.method)
        system = {"npsi": {"kp": args.npsi[0], "kv": args.npsi[1], "psi_dot": args.psi_dot}}
    else:
        a, b = args.scalar if args.scalar is not None else (-1.0, -2.0)
        r, system = frequency.scalar_delay_margin(a, b), {"scalar": {"a": a, "b": b}}
        A, Ad = [[a]], [[b]]
    out = {"system": system, **r.to_dict()}
    if A is not None and r.stable_at_zero and math.isfinite(r.margin):
        # independent check: the rightmost root just below and just above the margin (spectral method)
        below = frequency.rightmost_root(A, Ad, r.margin * (1 - 1e-3))
        above = frequency.rightmost_root(A, Ad, r.margin * (1 + 1e-3))
        out["check"] = {"rightmost_real_part_below": below.real, "rightmost_real_part_above": above.real,
                        "consistent": bool(below.real < 0 < above.real)}
    _emit(out)
    return 0


def _check_gains(args) -> int:
    from orchestrator.analysis.lmi import check_thesis_gains

    rows = check_thesis_gains(args.epsilon)
    _emit({"epsilon": args.epsilon, "gains": rows, "all_feasible": all(r["feasible"] for r in rows)})
    return 0 if all(r["feasible"] for r in rows) else 1


# ---------------------------------------------------------------------------------------------- write-params
def write_gain_scenario(scenario: Path | None, component: str | None, out: Path | None, name: str, gain,
                        coordinates: str | None = None, provenance: str = "") -> dict:
    """Copy ``scenario`` to ``out`` (which must not exist) with ``gain`` as the matrix parameter ``name`` of
    ``component``. The original's leading comment block is kept, a provenance comment added; relative FMU paths
    are rewritten relative to the new file. If the component sets ``coordinates`` to something else than the
    coordinates the gain was computed in, the copy is refused; if it does not set it and the gain is in (4.44)
    ('sum'), ``coordinates: sum`` is written too (the Predictor FMU's default is 'pv')."""
    import numpy as np
    import yaml

    if scenario is None or component is None or out is None:
        missing = [f for f, v in (("--write-params", scenario), ("--component", component), ("--out", out))
                   if v is None]
        raise UserError(f"writing a gain needs --write-params SCENARIO, --component NAME and --out NEW_SCENARIO "
                        f"together; missing {', '.join(missing)}")
    from orchestrator.scenario.schema import _load_yaml, merge_bases, read_text_file

    scenario, out = Path(scenario), Path(out)
    try:  # within a scenario file's limits (regular file, size, YAML alias expansion): the copy is dumped whole
        text = read_text_file(scenario, "scenario")
        data, lines = _load_yaml(text, str(scenario))
        if isinstance(data, dict) and "base" in data:  # the copy stands alone: its base chain merged in
            data, _, _ = merge_bases(data, lines, scenario)
    except UserError as exc:
        raise UserError(f"--write-params: {exc}") from None
    if out.exists():
        raise UserError(f"--out: {out} already exists; choose a new path (an existing scenario is never "
                        f"overwritten)")
    if out.resolve() == scenario.resolve():
        raise UserError("--out must differ from the scenario being copied")
    comps = data.get("components") if isinstance(data, dict) else None
    if not isinstance(comps, dict):
        raise UserError(f"{scenario}: components: missing or not a mapping")
    if component not in comps:
        raise UserError(f"{scenario}: components: no component {component!r}{did_you_mean(component, comps)}; "
                        f"components: {', '.join(comps)}")
    spec = comps[component]
    if not isinstance(spec, dict):
        raise UserError(f"{scenario}: components.{component}: not a mapping")
    params = spec.get("parameters")
    if params is None:
        params = spec["parameters"] = {}
    if not isinstance(params, dict):
        raise UserError(f"{scenario}: components.{component}.parameters: not a mapping")
    notes = []
    have = params.get("coordinates")
    if coordinates in ("pv", "sum") and have is not None and have != coordinates:
        raise UserError(f"{scenario}: components.{component}.parameters.coordinates is {have!r} but the gain "
                        f"{name} was computed in the {coordinates!r} coordinates; set coordinates: {coordinates} "
                        f"(or compute the gain in {have!r})")
    if coordinates == "sum" and have is None:
        params["coordinates"] = "sum"
        notes.append("coordinates: sum written too (the gain is in (4.44); the Predictor's default is pv)")
    if coordinates == "image":
        notes.append("the gain is in the visual-servoing coordinates [q - v; v] of Section 4.4.2")
    G = np.asarray(gain, dtype=float)
    params[name] = [[_clean(x) for x in row] for row in G]
    new_dir = out.resolve().parent
    for cname, cspec in comps.items():
        fmu = cspec.get("fmu") if isinstance(cspec, dict) else None
        if isinstance(fmu, str) and fmu.endswith(".fmu") and not os.path.isabs(fmu):
            cspec["fmu"] = os.path.relpath((scenario.resolve().parent / fmu).resolve(), new_dir)
            notes.append(f"components.{cname}.fmu rewritten relative to the new file")
    header = []
    for line in text.splitlines():
        if line.startswith("#") or not line.strip():
            header.append(line)
        else:
            break
    body = yaml.safe_dump(data, sort_keys=False, default_flow_style=None, width=120)
    lines = [f"# Copy of {scenario} with components.{component}.parameters.{name} from the delay analysis:",
             f"# {provenance}" if provenance else "#", *header, body]
    out.parent.mkdir(parents=True, exist_ok=True)
    try:
        with open(out, "x") as f:
            f.write("\n".join(lines).rstrip("\n") + "\n")
    except FileExistsError:
        raise UserError(f"--out: {out} already exists; choose a new path") from None
    return {"scenario": str(out), "from": str(scenario), "component": component, "parameter": name,
            "shape": list(G.shape), "notes": notes}


def _clean(x: float) -> float:
    v = round(float(x), 10)
    return 0.0 if v == 0 else v


if __name__ == "__main__":  # python -m orchestrator.cli.lmi ...: the same commands without the main CLI
    parser = argparse.ArgumentParser(prog="orchestrator")
    sp = parser.add_subparsers(dest="command", required=True)
    register(sp)
    ns = parser.parse_args()
    try:
        sys.exit(run(ns))
    except UserError as exc:
        print(f"orchestrator lmi: error: {exc}", file=sys.stderr)
        sys.exit(exc.exit_code)
