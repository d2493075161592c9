"""Which Python interpreter has the modules a tool needs (standard library only).

A machine often has several: Debian's /usr/bin/python3, which python3-numpy, python3-h5py and
the others install into, and e.g. a pyenv or a venv first on PATH, which may have none of them.
`require` checks the running interpreter; when it lacks a module it runs the same program again
with the first other interpreter that has them all, and when none has, it says which interpreter
lacks what and exits with status 2.
"""
import importlib.util
import os
import shutil
import subprocess
import sys

# Debian's package for each module the tools import.
DEBIAN = {
    "numpy": "python3-numpy",
    "h5py": "python3-h5py",
    "matplotlib": "python3-matplotlib",
    "zmq": "python3-zmq",
    "google.protobuf": "python3-protobuf",
    "PIL": "python3-pil",
}
_AGAIN = "THINFSI_PYTHON_AGAIN"  # set for the second run, so that it never loops


def missing(modules):
    """The modules of `modules` that this interpreter cannot import."""
    out = []
    for m in modules:
        try:
            if importlib.util.find_spec(m) is None:
                out.append(m)
        except (ImportError, ValueError):  # a missing parent package
            out.append(m)
    return out


def missing_in(python, modules):
    """The modules that the interpreter `python` cannot import (all of them if it does not run)."""
    code = ("import importlib.util, sys\n"
            "def ok(m):\n"
            "    try:\n"
            "        return importlib.util.find_spec(m) is not None\n"
            "    except (ImportError, ValueError):\n"
            "        return False\n"
            "print(' '.join(m for m in sys.argv[1:] if not ok(m)))\n")
    try:
        r = subprocess.run([python, "-c", code] + list(modules), capture_output=True, text=True,
                           timeout=30)
    except (OSError, subprocess.TimeoutExpired):
        return list(modules)
    return r.stdout.split() if r.returncode == 0 else list(modules)


def _key(path):
    """Two paths of one interpreter have the same key. Only the folder's links are resolved: a
    venv's python3 links to the interpreter it was made from but has its own modules."""
    return os.path.join(os.path.realpath(os.path.dirname(os.path.abspath(path))),
                        os.path.basename(path))


def candidates():
    """Other interpreters to try: $THINFSI_PYTHON, Debian's /usr/bin/python3, then each python3
    on PATH; the running one and duplicates left out."""
    seen = {_key(sys.executable)}
    found = []
    names = [os.environ.get("THINFSI_PYTHON", ""), "/usr/bin/python3"]
    for d in os.environ.get("PATH", "").split(os.pathsep):
        names.append(os.path.join(d, "python3"))
    for n in names:
        if not n:
            continue
        path = shutil.which(n) if os.sep not in n else (n if os.access(n, os.X_OK) else None)
        if path and _key(path) not in seen:
            seen.add(_key(path))
            found.append(path)
    return found


def install_hint(modules):
    return "apt-get install " + " ".join(DEBIAN.get(m, m) for m in modules)


def _command(python):
    """The command line that runs this program again under `python`."""
    main = sys.modules.get("__main__")
    spec = getattr(main, "__spec__", None)
    if spec is not None and spec.name:  # python3 -m package.module
        name = spec.name[:-len(".__main__")] if spec.name.endswith(".__main__") else spec.name
        return [python, "-m", name] + sys.argv[1:]
    return [python, os.path.abspath(sys.argv[0])] + sys.argv[1:]


def require(prog, modules):
    """Returns when this interpreter can import every module of `modules`. Otherwise runs the
    program again under the first other interpreter that can (saying so on stderr), or prints
    which interpreter lacks which module and exits with status 2."""
    lack = missing(modules)
    if not lack:
        return
    report = [f"{sys.executable} (Python {sys.version.split()[0]}) lacks {', '.join(lack)}"]
    debian = lack if _key(sys.executable) == _key("/usr/bin/python3") else None
    if not os.environ.get(_AGAIN):
        for python in candidates():
            other = missing_in(python, modules)
            if not other:
                print(f"{prog}: {report[0]}; running with {python}, which has them",
                      file=sys.stderr, flush=True)
                env = dict(os.environ, **{_AGAIN: "1"})
                root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
                env["PYTHONPATH"] = os.pathsep.join(
                    [root] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
                cmd = _command(python)
                os.execve(cmd[0], cmd, env)
            report.append(f"{python} lacks {', '.join(other)}")
            if _key(python) == _key("/usr/bin/python3"):
                debian = other
    print(f"{prog}: error: no Python interpreter here has {', '.join(modules)}: "
          + "; ".join(report) + f". Debian: {install_hint(debian or lack)}"
          + (" (for /usr/bin/python3)" if debian else "") + ", or run "
          "with an interpreter that has them (THINFSI_PYTHON=/path/to/python3)",
          file=sys.stderr)
    sys.exit(2)
