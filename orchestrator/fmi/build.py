"""Build the component FMUs from ``fmus/`` into a content-addressed cache: pythonfmu FMUs from a shell script,
native C FMUs from a source folder (modelDescription.xml and C files, compiled with gcc against fmpy's FMI headers).

Each FMU bundles the shell base class and the model modules its script imports (followed transitively through
relative imports) under a package name unique to that FMU and source hash, ``qcs_<id>_<hash>``: pythonfmu FMUs
share one interpreter, so two FMUs bundling a module of the same name would otherwise run one another's code.
The cache key is a hash of every bundled source, the pythonfmu version and the bundle format, so an FMU is
rebuilt exactly when something it contains changed. Builds are written to a temporary file and renamed, so
concurrent campaign workers never see a half-written FMU.
"""
from __future__ import annotations

import ast
import hashlib
import json
import os
import re
import shutil
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

from orchestrator.errors import UserError

BUNDLE_FORMAT = 3  # 2: our own linux64 FMI binary and resources/qcs_python.txt; 3: it uses the shell's access functions
FMUS_ROOT = Path(__file__).resolve().parents[2] / "fmus"
_IMPORT_LINE = re.compile(r"^(\s*)(from|import)\s+fmus(\.|\s)", re.MULTILINE)


_announced = False  # "building FMUs" has been said in this process


def _announce_build(cache: Path, force: bool) -> None:
    """One line on stderr before the first FMU this process builds: the first run on a machine waits tens of
    seconds for them, and should say why. Nothing when every FMU comes from the cache."""
    global _announced
    if not _announced:
        _announced = True
        why = "--force" if force else "first use, or their sources changed"
        print(f"building FMUs ({why}) into {cache} ...", file=sys.stderr, flush=True)


def cache_dir() -> Path:
    """Where built FMUs live: $QCS_FMU_CACHE, else $XDG_CACHE_HOME/quadrotor-cosim/fmus (~/.cache by default)."""
    env = os.environ.get("QCS_FMU_CACHE")
    if env:
        return Path(env).expanduser().resolve()
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return (base / "quadrotor-cosim" / "fmus").resolve()


@dataclass(frozen=True)
class BuildResult:
    model_identifier: str
    path: Path
    source_hash: str
    rebuilt: bool


def builtin_components() -> dict[str, Path]:
    from fmus import COMPONENTS
    return dict(COMPONENTS)


def implementation_of(source: Path) -> str:
    """"native" for a built-in FMU built from a C source folder, "python" for one built from a pythonfmu script."""
    return "native" if Path(source).is_dir() else "python"


def native_twins(components: dict[str, Path] | None = None) -> dict[str, str]:
    """Each pythonfmu FMU that has a native C twin -> the twin's name: the twin of ``X`` is ``XC``."""
    components = builtin_components() if components is None else components
    return {name: f"{name}C" for name, source in components.items()
            if implementation_of(source) == "python" and f"{name}C" in components
            and implementation_of(components[f"{name}C"]) == "native"}


@dataclass(frozen=True)
class Implementations:
    """What a built-in FMU is, for the FMU tables (`orchestrator fmus`, docs/reference/fmus.md)."""
    name: str
    implementation: str  # python | native
    python: str | None  # the pythonfmu FMU of this model: this one, or the twin's original; None: native only
    native: str | None  # the native C FMU of this model: this one, or its twin; None: Python only
    source_fmu: bool  # it carries C sources and a build description that another platform compiles
    host_needs: str  # what a tool other than this project needs to run it


def implementations(name: str, python_version: str | None = None) -> Implementations:
    """The implementations of built-in FMU ``name``; ``python_version`` (default: this interpreter's) is the
    Python a pythonfmu FMU built here embeds (its resources/qcs_python.txt names it; elsewhere PYTHONHOME and
    PYTHONPATH say where one is)."""
    from orchestrator.extras import FMU_EXTRAS

    components = builtin_components()
    twins = native_twins(components)
    originals = {twin: python for python, twin in twins.items()}
    if implementation_of(components[name]) == "native":
        return Implementations(name, "native", originals.get(name), name, True,
                               "nothing (the linux64 binary needs only glibc); elsewhere a C compiler")
    version = python_version or f"{sys.version_info.major}.{sys.version_info.minor}"
    extra = f" + {FMU_EXTRAS[name]}" if name in FMU_EXTRAS else ""
    return Implementations(name, "python", name, twins.get(name), False,
                           f"Python {version} + numpy{extra}")


def _module_file(dotted: str) -> Path:
    parts = dotted.split(".")
    assert parts[0] == "fmus"
    base = FMUS_ROOT.joinpath(*parts[1:])
    if base.with_suffix(".py").is_file():
        return base.with_suffix(".py")
    if (base / "__init__.py").is_file():
        return base / "__init__.py"
    raise UserError(f"the FMU sources import {dotted!r}, which is not a module under {FMUS_ROOT}")


#: (path, package, mtime, size) -> what _imports_of found: a campaign worker resolves the same built-in FMUs for
#: every run, and parsing their sources each time cost more than a native run's whole set-up; keyed by the
#: file's stat, so an edited source is parsed again (and its FMU's hash changes, as the campaign's stale check
#: expects)
_imports_found: dict[tuple[str, str, int, int], frozenset[str]] = {}


def _imports_of(path: Path, package: str) -> set[str]:
    """Dotted names of the ``fmus`` modules that ``path`` (a module of ``package``) imports."""
    st = path.stat()
    key = (str(path), package, st.st_mtime_ns, st.st_size)
    if key not in _imports_found:
        _imports_found[key] = frozenset(_parse_imports(path, package))
    return set(_imports_found[key])


def _parse_imports(path: Path, package: str) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            if module == "fmus" or module.startswith("fmus."):
                for alias in node.names:
                    candidate = f"{module}.{alias.name}"
                    try:
                        _module_file(candidate)
                        found.add(candidate)
                    except UserError:
                        found.add(module)
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("fmus."):
                    found.add(alias.name)
    return {m for m in found if m != "fmus"}


def bundled_modules(script: Path) -> list[str]:
    """All ``fmus`` modules the script needs, transitively, in a stable order."""
    todo = sorted(_imports_of(script, "fmus.components"))
    seen: set[str] = set()
    while todo:
        mod = todo.pop()
        if mod in seen:
            continue
        seen.add(mod)
        path = _module_file(mod)
        package = mod if path.name == "__init__.py" else mod.rsplit(".", 1)[0]
        todo.extend(sorted(_imports_of(path, package) - seen))
        # Importing fmus.models.x also imports the package fmus.models itself.
        parts = mod.split(".")
        for i in range(2, len(parts)):
            parent = ".".join(parts[:i])
            if parent not in seen:
                todo.append(parent)
    return sorted(seen)


def _model_identifier(script: Path) -> str:
    tree = ast.parse(script.read_text(encoding="utf-8"))
    names = [n.name for n in tree.body if isinstance(n, ast.ClassDef)
             and any(isinstance(b, ast.Name) and b.id == "FmuShell" for b in n.bases)]
    if len(names) != 1:
        raise UserError(f"{script}: expected exactly one class deriving from FmuShell, found {names or 'none'}")
    return names[0]


def source_hash(script: Path) -> str:
    if Path(script).is_dir():
        return native_source_hash(Path(script))
    import pythonfmu

    h = hashlib.sha256()
    h.update(f"bundle-format={BUNDLE_FORMAT};pythonfmu={pythonfmu.__version__}\n".encode())
    h.update(b"script\0" + script.read_bytes())
    for mod in bundled_modules(script):
        h.update(f"\0{mod}\0".encode() + _module_file(mod).read_bytes())
    h.update(b"\0native\0" + _export_sources_bytes(NATIVE_EXPORT_SOURCE))
    return h.hexdigest()


def build_fmu(script: Path, cache: Path | None = None, *, force: bool = False) -> BuildResult:
    """Build one FMU from a shell script or a native source folder (cached by content hash); validate it;
    return its path."""
    script = Path(script).resolve()
    if script.is_dir():
        return build_native_fmu(script, cache, force=force)
    if not script.is_file():
        raise UserError(f"FMU source {script} does not exist (expected a pythonfmu shell script or a folder "
                        f"with modelDescription.xml and the C sources of a native FMU)")
    cache = cache or cache_dir()
    model_id = _model_identifier(script)
    digest = source_hash(script)
    target = cache / f"{model_id}-{digest[:16]}.fmu"
    if target.exists() and not force:
        return BuildResult(model_id, target, digest, rebuilt=False)
    _announce_build(cache, force)
    cache.mkdir(parents=True, exist_ok=True)

    from pythonfmu import FmuBuilder

    package = f"qcs_{model_id.lower()}_{digest[:10]}"
    with tempfile.TemporaryDirectory(prefix="qcs_build_") as tmp:
        stage = Path(tmp) / "stage"
        (stage / package).mkdir(parents=True)
        (stage / package / "__init__.py").write_text(
            f'"""Private copy of the fmus package bundled into {model_id} (source hash {digest[:16]})."""\n')
        for mod in bundled_modules(script):
            src = _module_file(mod)
            rel = src.relative_to(FMUS_ROOT)
            dst = stage / package / rel
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dst)
            init = dst.parent / "__init__.py"
            if not init.exists():
                init.write_text("")
        (stage / "qcs_build.json").write_text(json.dumps(
            {"model_identifier": model_id, "source_hash": digest, "version": _project_version()}))
        staged_script = stage / f"{package}_fmu.py"
        text = script.read_text(encoding="utf-8")
        staged_script.write_text(_IMPORT_LINE.sub(lambda m: f"{m.group(1)}{m.group(2)} {package}{m.group(3)}", text))
        partial = cache / f".{model_id}-{digest[:16]}.{os.getpid()}.partial.fmu"
        sys_path_before = list(sys.path)
        try:
            FmuBuilder.build_FMU(staged_script, dest=partial,
                                 project_files=[stage / package, stage / "qcs_build.json"],
                                 needsExecutionTool="false", canGetAndSetFMUstate="true",
                                 canSerializeFMUstate="true")
        except Exception as exc:  # pythonfmu reports model errors as plain exceptions
            partial.unlink(missing_ok=True)
            raise UserError(f"building {model_id} from {script} failed: {type(exc).__name__}: {exc}") from exc
        finally:
            sys.path[:] = sys_path_before
        replace_linux_binary(partial, model_id, cache)
        _publish(partial, target, model_id, script)
    return BuildResult(model_id, target, digest, rebuilt=True)


# ---------------------------------------------------------------------------------------- linux64 binary
# pythonfmu 0.7.0's libpythonfmu-export.so aborts every non-Python host at exit (it finalises the interpreter
# from a static that is destroyed twice) and needs LD_PRELOAD and PYTHONHOME there; its sdist ships no
# sources. fmus/native/pythonfmu_export/qcs_fmi2_python.c is a replacement written for this project: the
# same calls into the Python slave (bit-identical results), libpython found and started by the library itself.
NATIVE_EXPORT_SOURCE = FMUS_ROOT / "native" / "pythonfmu_export" / "qcs_fmi2_python.c"
#: the FMI 3.0 binary of the same pythonfmu FMUs (issue 22), on the same Python embedding as the FMI 2.0 one
NATIVE_EXPORT3_SOURCE = NATIVE_EXPORT_SOURCE.with_name("qcs_fmi3_python.c")
#: the Python embedding both binaries include (qcs_python_embed.h)
NATIVE_EXPORT_HEADER = NATIVE_EXPORT_SOURCE.with_name("qcs_python_embed.h")


def _export_sources_bytes(source: Path) -> bytes:
    """What an export binary is compiled from (its source and the shared embedding), for the cache keys."""
    return b"\0".join(p.read_bytes() if p.is_file() else b"-" for p in (source, NATIVE_EXPORT_HEADER))
PYTHON_CONFIG_FILE = "qcs_python.txt"


# The flags of every C library the build compiles; they are part of the native FMUs' cache key. No -ffast-math,
# and no contraction of a * b + c into a fused multiply-add (gnu11's default, where the target has FMA): the
# native twins compute what the Python models compute, operation by operation.
C_FLAGS = ("-O2", "-shared", "-fPIC", "-fvisibility=hidden", "-std=gnu11", "-ffp-contract=off")


class NoCompilerError(UserError):
    """A native FMU is needed, and this machine cannot compile it (no C compiler, or not linux64)."""


def _no_compiler() -> str | None:
    """Why this machine cannot compile our C libraries, or None when it can (as far as we can tell)."""
    import platform

    if not sys.platform.startswith("linux") or platform.machine() not in ("x86_64", "AMD64"):
        return f"only linux64 binaries are built (this is {sys.platform}/{platform.machine()})"
    compiler = _compiler()[0]
    if not compiler:
        return "no C compiler (gcc or cc, or $CC) found"
    if not shutil.which(compiler):
        return f"the C compiler {compiler} ($CC) is not an executable on this machine"
    return None


def _compiler() -> list[str]:
    import shlex

    return shlex.split(os.environ.get("CC", "")) or [shutil.which("gcc") or shutil.which("cc") or ""]


def _compile_shared_library(sources: list[Path], target: Path, libraries: tuple[str, ...],
                            include: tuple[Path, ...] = ()) -> str | None:
    """Compile C sources into the shared library ``target`` (written atomically) against fmpy's FMI headers;
    None when done, else why it could not be (see _no_compiler, or the compiler's errors)."""
    import subprocess

    unable = _no_compiler()
    if unable:
        return unable
    compiler = _compiler()
    import fmpy

    target.parent.mkdir(parents=True, exist_ok=True)
    partial = target.with_name(f".{target.name}.{os.getpid()}.partial")
    cmd = [*compiler, *C_FLAGS, "-I", str(Path(fmpy.__file__).parent / "c-code"),
           *[a for d in include for a in ("-I", str(d))], *map(str, sources),
           "-o", str(partial), *libraries]
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    except (OSError, subprocess.TimeoutExpired) as exc:
        return f"{compiler[0]} failed to run: {exc}"
    if proc.returncode != 0:
        partial.unlink(missing_ok=True)
        return f"{' '.join(cmd)} failed:\n{proc.stderr.strip()}"
    os.replace(partial, target)
    return None


def _compile_export_library(cache: Path, source: Path = NATIVE_EXPORT_SOURCE) -> Path | str:
    """The compiled FMI binary of the pythonfmu FMUs (``source``: the FMI 2.0 or the FMI 3.0 one; cached by the
    hash of its sources), or why it could not be built."""
    missing = [p for p in (source, NATIVE_EXPORT_HEADER) if not p.is_file()]
    if missing:
        return f"its source {missing[0]} is not installed"
    digest = hashlib.sha256(_export_sources_bytes(source)).hexdigest()[:16]
    target = cache / "native" / f"{source.stem}-{digest}.so"
    if target.exists():
        return target
    problem = _compile_shared_library([source], target, ("-ldl", "-lpthread"))
    return problem if problem else target


def _python_config() -> str:
    """resources/qcs_python.txt: the building interpreter, which a non-Python host loads when it exists."""
    import sysconfig

    lines = [f"version={sys.version_info.major}.{sys.version_info.minor}", f"executable={sys.executable}"]
    libdir, soname = sysconfig.get_config_var("LIBDIR"), sysconfig.get_config_var("INSTSONAME")
    if libdir and soname and (Path(libdir) / soname).is_file():
        lines.append(f"libpython={Path(libdir) / soname}")
    for key in ("purelib", "platlib"):
        site = f"site={sysconfig.get_path(key)}"
        if site not in lines:
            lines.append(site)
    return "\n".join(lines) + "\n"


def replace_linux_binary(fmu: Path, model_id: str, cache: Path) -> None:
    """Put the replacement binary and qcs_python.txt into a built FMU; keep pythonfmu's binary (and warn)
    when it cannot be compiled: Python hosts do not notice, C hosts then need LD_PRELOAD and PYTHONHOME and
    abort at exit."""
    import warnings
    import zipfile

    library = _compile_export_library(cache)
    if isinstance(library, str):
        warnings.warn(f"{model_id}: keeping pythonfmu's own linux64 binary, because {library}. The FMU works "
                      "in Python hosts as before; a C/C++ host (libcosim, OMSimulator, Simulink) then needs "
                      "LD_PRELOAD=<libpython3.X.so> and PYTHONHOME, and aborts at exit (rc 134). Once a "
                      "compiler is installed, `orchestrator build --force` rebuilds the cached FMUs.",
                      RuntimeWarning, stacklevel=3)
        return
    binary = f"binaries/linux64/{model_id}.so"
    rewritten = fmu.with_name(fmu.name + ".rewrite")
    with zipfile.ZipFile(fmu) as src, zipfile.ZipFile(rewritten, "w", zipfile.ZIP_DEFLATED) as dst:
        for item in src.infolist():
            if item.filename not in (binary, f"resources/{PYTHON_CONFIG_FILE}"):
                dst.writestr(item, src.read(item))
        dst.write(library, binary)
        dst.writestr(f"resources/{PYTHON_CONFIG_FILE}", _python_config())
    os.replace(rewritten, fmu)


# ---------------------------------------------------------------------------------------- native C FMUs
# A native FMU's source folder holds its modelDescription.xml and its C files (*.c, *.h); the FMU carries them
# under sources/ (listed in the model description's SourceFiles) so that other platforms can compile it.
NATIVE_DESCRIPTION = "modelDescription.xml"
NATIVE_LIBRARIES = ("-lm",)
#: this build links libm, so the sources need not find it themselves (fmus/native/common/qcs_libm.h)
NATIVE_DEFINES = ("-DQCS_LIBM_LINKED",)
#: what a foreign build is told in sources/buildDescription.xml: the C dialect, the flags equal results need
#: (no FMA contraction; see C_FLAGS), the definitions that give strict ISO C the POSIX/GNU names the sources
#: use (M_PI: glibc's _DEFAULT_SOURCE, MSVC's _USE_MATH_DEFINES), and the library
BUILD_LANGUAGE, BUILD_OPTIONS, BUILD_LIBRARY = "C11", "-ffp-contract=off", "m"
BUILD_DEFINITIONS = (("_DEFAULT_SOURCE", "glibc: M_PI and the other POSIX/GNU names in strict ISO C"),
                     ("_USE_MATH_DEFINES", "MSVC: M_PI"))
BUILD_DESCRIPTION = "buildDescription.xml"
NATIVE_FORMAT = 2  # 2: sources/buildDescription.xml (build_description: bump when its text changes)


#: headers every native FMU may include (qcs_fmi2_common.h: the FMI functions they share); bundled into each one
NATIVE_COMMON = FMUS_ROOT / "native" / "common"


#: a twin's FMI 3 wrapper beside its FMI 2 one (fmi3_<name>.c, issue 22): not a source of the FMI 2 FMU
FMI3_WRAPPER_PREFIX = "fmi3_"


#: the FMI 2 wrapper of a twin that has an FMI 3 one: not a source of the FMI 3 FMU
FMI2_WRAPPER_PREFIX = "fmi2_"
#: the FMI versions `orchestrator build --fmi` knows, and what "both" means
FMI_VERSIONS = {"2": (2,), "3": (3,), "both": (2, 3)}


def _native_sources(folder: Path, fmi_version: int = 2) -> list[Path]:
    """The FMU's own C files and the common headers, which its sources/ carry beside them; of the two wrappers
    of a twin, the one of ``fmi_version``."""
    left_out = FMI3_WRAPPER_PREFIX if fmi_version == 2 else FMI2_WRAPPER_PREFIX
    own = sorted(p for p in folder.iterdir() if p.is_file() and p.suffix in (".c", ".h")
                 and not (p.suffix == ".c" and p.name.startswith(left_out)))
    names = {p.name for p in own}
    common = sorted(p for p in NATIVE_COMMON.glob("*.h") if p.name not in names) if NATIVE_COMMON.is_dir() else []
    return own + common


def has_fmi3_wrapper(folder: Path) -> bool:
    """Whether a native FMU's source folder holds an FMI 3 wrapper (fmi3_<name>.c) beside its FMI 2 one."""
    return Path(folder).is_dir() and any(Path(folder).glob(f"{FMI3_WRAPPER_PREFIX}*.c"))


def native_source_hash(folder: Path, fmi_version: int = 2) -> str:
    """The cache key of a native FMU: its model description, its C sources, the compiler flags, BUNDLE_FORMAT
    (and, for FMI 3, the generator of its model description)."""
    h = hashlib.sha256()
    if fmi_version == 3:
        from orchestrator.fmi import fmi3_description

        h.update(b"fmi3\0" + Path(fmi3_description.__file__).read_bytes())
    h.update(f"bundle-format={BUNDLE_FORMAT};native={NATIVE_FORMAT};"
             f"flags={' '.join(C_FLAGS + NATIVE_DEFINES + NATIVE_LIBRARIES)};"
             f"described={(BUILD_LANGUAGE, BUILD_OPTIONS, BUILD_LIBRARY, BUILD_DEFINITIONS)!r}\n".encode())
    description = folder / NATIVE_DESCRIPTION
    h.update(b"description\0" + (description.read_bytes() if description.is_file() else b"-"))
    for path in _native_sources(folder, fmi_version):
        h.update(f"\0{path.name}\0".encode() + path.read_bytes())
    return h.hexdigest()


def _native_identity(folder: Path, sources: list[Path], fmi_version: int = 2) -> str:
    """The model identifier declared in a native FMU's model description, after checking that its source
    folder is complete and that the guid is the one its C code checks."""
    import xml.etree.ElementTree as ET

    description = folder / NATIVE_DESCRIPTION
    if not description.is_file():
        raise UserError(f"native FMU source folder {folder} has no {NATIVE_DESCRIPTION}")
    if not any(p.suffix == ".c" for p in sources):
        raise UserError(f"native FMU source folder {folder} has no C source (*.c)")
    try:
        root = ET.parse(description).getroot()
    except ET.ParseError as exc:
        raise UserError(f"{description}: not well-formed XML: {exc}") from None
    cosim = root.find("CoSimulation")
    if cosim is None or not cosim.get("modelIdentifier"):
        raise UserError(f"{description}: expected a CoSimulation element with a modelIdentifier")
    guid = root.get("guid", "")
    if not any(guid and guid in p.read_text(encoding="utf-8", errors="replace") for p in sources):
        raise UserError(f"{description}: guid {guid!r} appears in none of the C sources of {folder}; the "
                        f"binary would refuse to instantiate (or accept the wrong description)")
    # (the FMI 3 FMU's sources are its buildDescription.xml's, with the FMI 3 wrapper for the FMI 2 one)
    listed = {f.get("name") for f in cosim.findall("SourceFiles/File")} if fmi_version == 2 else set()
    missing = sorted(listed - {p.name for p in sources})
    if missing:
        raise UserError(f"{description}: SourceFiles lists {', '.join(missing)}, not in {folder}")
    return cosim.get("modelIdentifier")


#: the stat of a native source folder's files and the FMI version -> (model identifier, source hash)
_native_identities: dict[tuple, tuple[str, str]] = {}


def build_native_fmu(folder: Path, cache: Path | None = None, *, force: bool = False,
                     fmi_version: int = 2) -> BuildResult:
    """Compile a native C FMU from its source folder (cached by content hash); validate it; return its path.
    With ``fmi_version=3``: the FMI 3.0 FMU of a twin, from its fmi3_<name>.c and the model description
    generated from the FMI 2 one (orchestrator/fmi/fmi3_description.py), cached as <id>-fmi3-<hash>.fmu."""
    import zipfile

    folder = Path(folder).resolve()
    if fmi_version == 3 and not has_fmi3_wrapper(folder):
        raise UserError(f"the native FMU in {folder} has no FMI 3 wrapper ({FMI3_WRAPPER_PREFIX}<name>.c): it is "
                        f"built as FMI 2.0 only")
    sources = _native_sources(folder, fmi_version)
    # parsing the description and hashing the sources once per version of the files (a campaign worker asks for
    # the same twins every run); keyed by their stat, so an edited source is hashed again
    stamp = (fmi_version,) + tuple((str(p), p.stat().st_mtime_ns, p.stat().st_size)
                                   for p in sources + [folder / NATIVE_DESCRIPTION] if p.is_file())
    if stamp not in _native_identities:
        _native_identities[stamp] = (_native_identity(folder, sources, fmi_version),
                                     native_source_hash(folder, fmi_version))
    model_id, digest = _native_identities[stamp]
    cache = cache or cache_dir()
    version_tag = "-fmi3" if fmi_version == 3 else ""
    target = cache / f"{model_id}{version_tag}-{digest[:16]}.fmu"
    if target.exists() and not force:
        return BuildResult(model_id, target, digest, rebuilt=False)
    unable = _no_compiler()
    if unable:
        raise NoCompilerError(f"{model_id} is a native C FMU (sources in {folder}) and cannot be built here: "
                              f"{unable}. Install gcc (or set $CC to a C compiler) to use it; the pythonfmu FMUs "
                              f"do not need one.")
    _announce_build(cache, force)
    cache.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="qcs_native_") as tmp:
        library = Path(tmp) / f"{model_id}.so"
        problem = _compile_shared_library([p for p in sources if p.suffix == ".c"], library,
                                          NATIVE_DEFINES + NATIVE_LIBRARIES, include=(NATIVE_COMMON,))
        if problem:
            raise UserError(f"compiling the native FMU {model_id} from {folder} failed: {problem}")
        partial = cache / f".{model_id}{version_tag}-{digest[:16]}.{os.getpid()}.partial.fmu"
        with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as z:
            if fmi_version == 3:
                from orchestrator.fmi.fmi3_description import fmi3_model_description

                z.writestr(NATIVE_DESCRIPTION, fmi3_model_description(folder / NATIVE_DESCRIPTION))
                z.write(library, f"binaries/x86_64-linux/{model_id}.so")  # FMI 3's platform tuple
            else:
                z.write(folder / NATIVE_DESCRIPTION, NATIVE_DESCRIPTION)
                z.write(library, f"binaries/linux64/{model_id}.so")
            for path in sources:
                z.write(path, f"sources/{path.name}")
            z.writestr(f"sources/{BUILD_DESCRIPTION}", build_description(model_id, sources))
    _publish(partial, target, model_id, folder)
    return BuildResult(model_id, target, digest, rebuilt=True)


def build_fmi3_fmu(name: str, cache: Path | None = None, *, force: bool = False) -> BuildResult:
    """The FMI 3.0 FMU of the built-in component ``name``: a native twin's from its FMI 3 wrapper, a Python
    component's from its pythonfmu FMU (build_python_fmi3_fmu)."""
    components = builtin_components()
    if name not in components:
        raise UserError(f"no built-in FMU named {name!r}; the built-in FMUs are {', '.join(sorted(components))}")
    source = components[name]
    if implementation_of(source) == "python":
        return build_python_fmi3_fmu(source, cache, force=force)
    return build_native_fmu(source, cache, force=force, fmi_version=3)


def fmi3_components() -> list[str]:
    """The built-in components that build as FMI 3.0: every Python component and the native FMUs with an FMI 3
    wrapper."""
    return [name for name, source in builtin_components().items()
            if implementation_of(source) == "python" or has_fmi3_wrapper(source)]


def python_fmi3_source_hash(script: Path) -> str:
    """The cache key of a Python component's FMI 3.0 FMU: its FMI 2.0 FMU's, the FMI 3 binary's sources and the
    generator of its model description."""
    from orchestrator.fmi import fmi3_description

    h = hashlib.sha256(f"fmi3;{source_hash(script)}\n".encode())
    h.update(b"\0binary\0" + _export_sources_bytes(NATIVE_EXPORT3_SOURCE))
    h.update(b"\0description\0" + Path(fmi3_description.__file__).read_bytes())
    return h.hexdigest()


#: the FMI 3 binary's table of the variables (resources/ of a Python component's FMI 3.0 FMU)
FMI3_VARIABLES_FILE = "qcs_fmi3_variables.txt"
_FMI3_TYPE_CODES = {"Float64": 0, "Int32": 1, "Boolean": 2, "String": 3}


def fmi3_variable_table(fmi3_description: str) -> str:
    """resources/qcs_fmi3_variables.txt: per variable of an FMI 3.0 model description its value reference, number
    of elements and type code (qcs_fmi3_python.c expands an array's value reference to its elements' with it)."""
    import xml.etree.ElementTree as ET

    lines = ["# value reference, elements, type (0 Float64, 1 Int32, 2 Boolean, 3 String, -1 time, -2 other)"]
    for var in ET.fromstring(fmi3_description.encode()).find("ModelVariables"):
        elements = 1
        for dim in var.findall("Dimension"):
            elements *= int(dim.get("start"))
        code = -1 if var.get("causality") == "independent" else _FMI3_TYPE_CODES.get(var.tag, -2)
        lines.append(f"{var.get('valueReference')} {elements} {code}")
    return "\n".join(lines) + "\n"


def build_python_fmi3_fmu(script: Path, cache: Path | None = None, *, force: bool = False) -> BuildResult:
    """The FMI 3.0 FMU of a pythonfmu component: its FMI 2.0 FMU (built_fmu) repacked with the FMI 3.0 model
    description generated from its FMI 2.0 one and the FMI 3 binary (qcs_fmi3_python.c) at
    binaries/x86_64-linux/<id>.so, its resources (the slave's Python code, qcs_python.txt) kept; cached as
    <id>-fmi3-<hash>.fmu. The same Python slave class runs under both binaries."""
    import zipfile

    from orchestrator.fmi.fmi3_description import fmi3_model_description

    script = Path(script).resolve()
    cache = cache or cache_dir()
    fmi2 = build_fmu(script, cache, force=force)
    digest = python_fmi3_source_hash(script)
    target = cache / f"{fmi2.model_identifier}-fmi3-{digest[:16]}.fmu"
    if target.exists() and not force:
        return BuildResult(fmi2.model_identifier, target, digest, rebuilt=False)
    library = _compile_export_library(cache, NATIVE_EXPORT3_SOURCE)
    if isinstance(library, str):
        raise NoCompilerError(f"{fmi2.model_identifier} cannot be built as FMI 3.0 here: its FMI 3 binary is "
                              f"compiled from {NATIVE_EXPORT3_SOURCE.name}, and {library}")
    _announce_build(cache, force)
    partial = cache / f".{fmi2.model_identifier}-fmi3-{digest[:16]}.{os.getpid()}.partial.fmu"
    with tempfile.TemporaryDirectory(prefix="qcs_fmi3_") as tmp, zipfile.ZipFile(fmi2.path) as src:
        description = Path(tmp) / NATIVE_DESCRIPTION
        description.write_bytes(src.read(NATIVE_DESCRIPTION))
        with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as dst:
            fmi3_description = fmi3_model_description(
                description, "the FMI 3 binary runs the same Python slave as the FMI 2 one (qcs_fmi3_python.c)")
            dst.writestr(NATIVE_DESCRIPTION, fmi3_description)
            for item in src.infolist():
                if item.filename.startswith("resources/") and item.filename != f"resources/{FMI3_VARIABLES_FILE}":
                    dst.writestr(item, src.read(item))
            dst.writestr(f"resources/{FMI3_VARIABLES_FILE}", fmi3_variable_table(fmi3_description))
            dst.write(library, f"binaries/x86_64-linux/{fmi2.model_identifier}.so")
    _publish(partial, target, fmi2.model_identifier, script)
    return BuildResult(fmi2.model_identifier, target, digest, rebuilt=True)


def build_description(model_id: str, sources: list[Path]) -> str:
    """sources/buildDescription.xml of a native FMU: how to compile it, in the FMI 3.0 format
    (fmi3BuildDescription.xsd), which a source FMU of FMI 2.0 carries beside its SourceFiles as the Reference-FMUs
    do. It is the one standard place that declares a library: libm, which glibc needs linked (-lm). An importer
    that does not read it (fmpy's builder reads SourceFiles only, for FMI 2.0) still gets an FMU that loads:
    qcs_libm.h finds libm itself."""
    from xml.sax.saxutils import quoteattr

    files = "\n".join([*(f"      <SourceFile name={quoteattr(p.name)}/>" for p in sources if p.suffix == ".c"),
                       *(f"      <PreprocessorDefinition name={quoteattr(name)} description={quoteattr(why)}/>"
                         for name, why in BUILD_DEFINITIONS)])
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<!-- How to compile {model_id} from these sources (written by quadrotor-cosim's FMU build). The FMI headers
     (fmi2Functions.h, ...) are the importer's; the headers here are found in this folder. -->
<fmiBuildDescription fmiVersion="3.0">
  <BuildConfiguration modelIdentifier={quoteattr(model_id)}>
    <SourceFileSet language="{BUILD_LANGUAGE}" compilerOptions="{BUILD_OPTIONS}">
{files}
    </SourceFileSet>
    <Library name="{BUILD_LIBRARY}" external="true" description="the C math library: link with -l{BUILD_LIBRARY} on \
Linux/glibc (without it the sources resolve libm.so.6 when the FMU is loaded); part of the C library elsewhere"/>
  </BuildConfiguration>
</fmiBuildDescription>
"""


def _publish(partial: Path, target: Path, model_id: str, source: Path) -> None:
    """Move a built FMU into the cache once it validates clean (atomically: readers never see half an FMU)."""
    problems = validate(partial)
    if problems:
        partial.unlink(missing_ok=True)
        raise UserError(f"{model_id} built from {source} does not validate:\n  " + "\n  ".join(problems))
    os.replace(partial, target)


def validate(fmu_path: Path) -> list[str]:
    """Messages of ``fmpy validate`` for an FMU (empty when clean)."""
    from fmpy.validation import validate_fmu

    return [str(p) for p in validate_fmu(str(fmu_path))]


def build_all(cache: Path | None = None, *, force: bool = False) -> list[BuildResult]:
    """Build every built-in FMU; a native one that this machine cannot compile is left out with a warning
    (a scenario that uses it still fails with the NoCompilerError)."""
    import warnings

    results = []
    for name, source in builtin_components().items():
        try:
            results.append(build_fmu(source, cache, force=force))
        except NoCompilerError as exc:
            warnings.warn(f"{name} not built: {exc}", RuntimeWarning, stacklevel=2)
    return results


def builtin_fmu_path(name: str, cache: Path | None = None) -> Path:
    """Path of a built-in FMU, building it first if the cache lacks the current version."""
    components = builtin_components()
    if name not in components:
        raise KeyError(name)
    return build_fmu(components[name], cache).path


def _project_version() -> str:
    try:
        from importlib.metadata import version
        return version("quadrotor-cosim")
    except Exception:
        return "0+unknown"
