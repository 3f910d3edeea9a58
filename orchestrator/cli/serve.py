"""``orchestrator serve FMU``: the command line of the FMU server (orchestrator/fmi/remote_server.py): which FMU,
its parameters, the address to bind and the CURVE keys."""
from __future__ import annotations

import ipaddress
import os
import sys
from pathlib import Path
from typing import Any

from orchestrator.errors import UserError, did_you_mean
from orchestrator.fmi.fmu import FmuModel, coerce_value, load_model
from orchestrator.fmi.remote import load_key
from orchestrator.fmi.remote_server import DEFAULT_BIND, STOP_GRACE_S, ModelServer, ServerKeys


def register(sub) -> None:
    from orchestrator.cli.help import BAD_INPUT, command

    s = sub.add_parser("serve", help="serve an FMU to masters over the network (a scenario component says "
                                     "remote: tcp://HOST:PORT)", **command(
        "Serve an FMU to co-simulation masters over ZeroMQ (needs the 'remote' extra): each connection gets its "
        "own instance, stepped in lockstep by the master; a scenario component names it with remote: "
        "tcp://HOST:PORT instead of fmu:. Runs until Ctrl-C or SIGTERM.",
        ["orchestrator serve AttitudeController --bind 127.0.0.1:5555",
         "orchestrator serve --generate-keys keys",
         "orchestrator serve AttitudeController --bind 0.0.0.0:5555 --allow-remote --curve-secret-key "
         "keys/server.key_secret --curve-client-key keys/client.key"],
        [(0, "stopped by Ctrl-C or SIGTERM (or the keys written, with --generate-keys)"), (2, BAD_INPUT)]))
    s.add_argument("fmu", nargs="?", help="built-in FMU name (see `orchestrator fmus`) or path to an FMI 2.0 CS FMU")
    s.add_argument("--bind", default=DEFAULT_BIND, metavar="HOST:PORT",
                   help=f"address to listen at (default {DEFAULT_BIND}; port 0 picks a free one, printed on "
                        "stdout); a host other than the loopback needs --allow-remote")
    s.add_argument("--set", dest="overrides", action="append", default=[], metavar="NAME=VALUE",
                   help="a parameter of every instance of the served FMU (YAML value, e.g. kp=[4,4,4]), "
                        "repeatable; parameters only: serve has no scenario, so its top-level keys (stop_time, ...) "
                        "and channels.NAME keys belong to the master's --set")
    s.add_argument("--allow-remote", action="store_true",
                   help="allow a --bind address other than the loopback: whoever reaches it can run the FMU")
    s.add_argument("--curve-secret-key", type=Path, metavar="FILE",
                   help="this server's CURVE key pair (server.key_secret from --generate-keys): clients must "
                        "authenticate")
    s.add_argument("--curve-client-key", type=Path, action="append", default=[], metavar="FILE_OR_DIR",
                   help="a client public key (client.key) or a folder of them, let in with CURVE; repeatable")
    s.add_argument("--generate-keys", type=Path, metavar="DIR",
                   help="write a server and a client CURVE key pair into DIR and exit")
    s.set_defaults(func=run)


def run(args) -> int:
    if args.generate_keys is not None:
        return _generate_keys(args.generate_keys)
    if not args.fmu:
        raise UserError("give the FMU to serve (a built-in name from `orchestrator fmus` or a path to an "
                        ".fmu), or --generate-keys DIR")
    model, xml, path = _load(args.fmu)
    values = _parameters(model, args.overrides)
    endpoint = bind_address(args.bind, args.allow_remote)
    keys = _server_keys(args.curve_secret_key, args.curve_client_key)
    if not _is_loopback(endpoint) and keys is None:
        print("orchestrator serve: warning: listening beyond this machine without CURVE authentication: anyone "
              "who reaches the port can instantiate and step the FMU", file=sys.stderr)
    import signal

    stopping: list[int] = []

    def stop(signum, frame):
        if not stopping:  # an FMU hung in a call may swallow the interrupt: the loop also checks the flag,
            stopping.append(signum)  # and the process ends by SIGALRM if the call does not return within 5 s
            signal.signal(signal.SIGALRM, signal.SIG_DFL)
            signal.alarm(STOP_GRACE_S)
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, stop)
    signal.signal(signal.SIGINT, stop)
    server = ModelServer(model, xml, values, endpoint, keys)
    try:
        print(f"serving {model.model_identifier} ({path}) at {server.address}"
              + (" with CURVE authentication" if keys else ""), flush=True)
        server.serve(until=lambda: bool(stopping))
    except KeyboardInterrupt:
        print("orchestrator serve: stopped", file=sys.stderr)
    finally:
        server.close()
    return 0


def _load(ref: str) -> tuple[FmuModel, bytes, Path]:
    import zipfile

    from orchestrator.fmi.build import build_fmu, builtin_components

    builtins = builtin_components()
    if ref in builtins:
        path = build_fmu(builtins[ref]).path
    else:
        path = Path(ref).expanduser()
        if not path.is_file():
            looks_like_name = "/" not in ref and not ref.endswith(".fmu")
            raise UserError(f"{ref!r} is neither a built-in FMU{did_you_mean(ref, builtins) if looks_like_name else ''}"
                            f" nor an existing file (looked for {path.absolute()}); built-in FMUs: "
                            f"{', '.join(builtins)}")
    model = load_model(path)
    with zipfile.ZipFile(path) as zf:
        return model, zf.read("modelDescription.xml"), path


class _SetKey:
    """What system._expand_value and _lookup need of a scenario, for the --set of serve: errors name the flag."""

    def __init__(self, item: str):
        self.item = item

    def error(self, key, problem: str) -> UserError:
        return UserError(f"serve --set {self.item!r}: {problem}")


def _parameters(model: FmuModel, overrides: list[str]) -> dict[str, Any]:
    from orchestrator.scenario.schema import parse_yaml_value
    from orchestrator.scenario.values import _expand_value, _lookup

    values: dict[str, Any] = {}
    for item in overrides:
        where = _SetKey(item)
        name, sep, text = item.partition("=")
        if not sep or not name:
            raise UserError(f"serve --set {item!r}: expected NAME=VALUE for a parameter of the served FMU (e.g. "
                            "--set kp=[4,4,4])")
        value = parse_yaml_value(text, f"serve --set {item!r}")
        for var_name, v in _expand_value(where, (), name, value):
            var = _lookup(where, (), model, var_name, ("parameter",), "served FMU")
            try:
                values[var.name] = coerce_value(var, v)
            except ValueError as exc:
                raise UserError(f"serve --set {item!r}: {exc}") from None
    return values


def bind_address(text: str, allow_remote: bool) -> str:
    """The ZeroMQ endpoint of --bind HOST:PORT (or PORT), refused when it is not the loopback and
    --allow-remote was not given."""
    host, sep, port = text.rpartition(":")
    if not sep:
        host, port = "127.0.0.1", text
    host = host.strip("[]") if host.startswith("[") else host
    host = "127.0.0.1" if host == "localhost" else host  # ZeroMQ binds addresses and interfaces, not host names
    if not port.isdigit() or not 0 <= int(port) < 65536 or not host:
        raise UserError(f"--bind {text!r}: expected HOST:PORT (e.g. 127.0.0.1:5555; port 0 picks a free one)")
    if not _is_loopback(host) and not allow_remote:
        raise UserError(f"--bind {text!r} listens beyond this machine: whoever reaches {host}:{port} can instantiate "
                        "the FMU and run its code on this machine. Add --allow-remote to mean it, and protect the "
                        "port with --curve-secret-key and --curve-client-key (README, \"Remote components\")")
    shown = f"[{host}]" if ":" in host else host
    return f"tcp://{shown}:{'*' if int(port) == 0 else port}"


def _is_loopback(host: str) -> bool:
    if host.startswith("tcp://"):
        host = host[6:].rpartition(":")[0].strip("[]")
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def _server_keys(secret_file: Path | None, client_files: list[Path]) -> ServerKeys | None:
    if secret_file is None:
        if client_files:
            raise UserError("--curve-client-key needs --curve-secret-key (the server's own key pair)")
        return None
    if not client_files:
        raise UserError("--curve-secret-key needs at least one --curve-client-key: the public keys of the masters "
                        "to let in")
    from orchestrator.files import check_regular
    from orchestrator.scenario.system import MAX_KEY_FILE_BYTES

    def key(path: Path, secret: bool) -> tuple[bytes, bytes | None]:
        check_regular(path, MAX_KEY_FILE_BYTES, "CURVE key file")  # zmq reads /dev/zero or a FIFO forever
        return load_key(path, secret)

    try:
        public, secret = key(secret_file, secret=True)
        clients = set()
        for item in client_files:
            files = sorted(item.glob("*.key")) if item.is_dir() else [item]
            if not files:
                raise ValueError(f"the folder {item} holds no public key files (*.key)")
            for f in files:
                clients.add(key(f, secret=False)[0])
    except ValueError as exc:
        raise UserError(str(exc)) from None
    return ServerKeys(public, secret, frozenset(clients))


def _generate_keys(folder: Path) -> int:
    from orchestrator.extras import require

    auth = require("zmq.auth", "orchestrator serve --generate-keys")

    names = ["server.key", "server.key_secret", "client.key", "client.key_secret"]
    taken = [n for n in names if (folder / n).exists()]
    if taken:
        raise UserError(f"--generate-keys {folder}: {', '.join(taken)} already exist(s); keys are never overwritten "
                        "(choose an empty folder)")
    mask = os.umask(0o077)  # the secret keys are never readable by others, not even for a moment
    try:
        folder.mkdir(parents=True, exist_ok=True)
        for who in ("server", "client"):
            auth.create_certificates(str(folder), who)
            (folder / f"{who}.key").chmod(0o644)  # public keys are meant to be handed out
    except OSError as exc:
        raise UserError(f"--generate-keys {folder}: {exc.strerror or exc}") from None
    finally:
        os.umask(mask)
    print(f"wrote {', '.join(str(folder / n) for n in names)}\n"
          f"server: orchestrator serve FMU --curve-secret-key {folder / 'server.key_secret'} "
          f"--curve-client-key {folder / 'client.key'} ...\n"
          f"scenario: curve: {{server_key: {folder / 'server.key'}, client_key: {folder / 'client.key_secret'}}}")
    return 0
