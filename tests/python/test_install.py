#!/usr/bin/python3
"""The package installed two ways and imported from a folder outside the repository, with its
protocol bindings found inside the installed package; and the scripts' choice of interpreter.

    test_install.py SOURCE_DIR BUILD_DIR SITE_DIR PROTOC CMAKE
      SITE_DIR: where `cmake --install` puts the package, relative to the prefix

1. `cmake --install BUILD_DIR --component python --prefix TMP/prefix`;
2. `pip install --no-build-isolation --no-deps --no-index --target TMP/pip` of a copy of python/
   and proto/ (its build hook generates the bindings);
each then imported with PYTHONPATH = that folder only, from TMP/elsewhere: the package, its
bindings (a message round trip), and `python3 -m thinfsi.plot` drawing a run. Last, a Python
without numpy (a bare venv) running scripts/plot_run.py: it runs itself again with one that has
numpy, or, told not to, names what it lacks.
"""
import os
import shutil
import subprocess
import sys
import tempfile

source, build, site, protoc, cmake = sys.argv[1:6]
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fake_run  # noqa: E402

CHECK = """
import os, sys
import thinfsi, thinfsi.protocol as p
from thinfsi import run, service, interpreter
from thinfsi.plot import cli as plot_cli
from thinfsi.flexible import cli as flexible_cli
root = sys.argv[1]
assert os.path.realpath(thinfsi.__file__).startswith(os.path.realpath(root)), thinfsi.__file__
pb = p.load()
bindings = os.path.realpath(os.path.join(root, "thinfsi", "_proto"))
assert os.path.realpath(p.location()) == bindings, p.location()
from thinfsi._proto import coupled_case_pb2
env = pb.Envelope(protocol_version=pb.PROTOCOL_VERSION_CURRENT, sequence=3)
env.advance.dt = 0.5
back = pb.Envelope.FromString(env.SerializeToString())
assert back.advance.dt == 0.5 and back.sequence == 3
assert coupled_case_pb2.DESCRIPTOR.package == "thinfsi"
print("imported", thinfsi.__file__, "bindings", p.location())
"""


def run(cmd, env=None, cwd=None, code=0):
    r = subprocess.run(cmd, env=env, cwd=cwd, capture_output=True, text=True)
    if r.returncode != code:
        raise AssertionError(f"{' '.join(cmd)}: exit {r.returncode} (wanted {code})\n"
                             f"{r.stdout}\n{r.stderr}")
    return r


def clean_env(pythonpath):
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONPATH", "THINFSI_PYTHON_PROTO_DIR", "THINFSI_PYTHON_AGAIN")}
    if pythonpath:
        env["PYTHONPATH"] = pythonpath
    return env


def check_installed(root, elsewhere, label):
    env = clean_env(root)
    out = run([sys.executable, "-c", CHECK, root], env=env, cwd=elsewhere).stdout
    assert "imported" in out, out
    folder = fake_run.write(os.path.join(elsewhere, f"run_{label}"))
    run([sys.executable, "-m", "thinfsi.plot", folder, "--no-history"], env=env, cwd=elsewhere)
    for name in ("pressure_t0.25000.png", "pressure_t0.50000.png", "plate_profiles.png"):
        assert os.path.isfile(os.path.join(folder, "plots", name)), (label, name)
    print(f"{label}: {out.strip()}")


def main():
    tmp = tempfile.mkdtemp(prefix="thinfsi_install_")
    try:
        elsewhere = os.path.join(tmp, "elsewhere")
        os.makedirs(elsewhere)

        prefix = os.path.join(tmp, "prefix")
        run([cmake, "--install", build, "--component", "python", "--prefix", prefix])
        check_installed(os.path.join(prefix, site), elsewhere, "cmake --install")

        copy = os.path.join(tmp, "src")
        ignore = shutil.ignore_patterns("__pycache__", "build", "*.egg-info")
        shutil.copytree(os.path.join(source, "python"), os.path.join(copy, "python"), ignore=ignore)
        shutil.copytree(os.path.join(source, "proto"), os.path.join(copy, "proto"))
        target = os.path.join(tmp, "pip")
        run([sys.executable, "-m", "pip", "install", "--quiet", "--no-build-isolation", "--no-deps",
             "--no-index", "--target", target, os.path.join(copy, "python")],
            env=dict(clean_env(None), PROTOC=protoc))
        assert os.path.isfile(os.path.join(target, "bin", "thinfsi-plot-run"))
        check_installed(target, elsewhere, "pip install --target")

        bare = os.path.join(tmp, "bare")
        run([sys.executable, "-m", "venv", "--without-pip", bare])
        python = os.path.join(bare, "bin", "python3")
        run([python, "-c", "import numpy"], code=1)
        folder = fake_run.write(os.path.join(elsewhere, "run_bare"))
        script = os.path.join(source, "scripts", "plot_run.py")
        r = run([python, script, folder, "--no-fields"], env=clean_env(None), cwd=elsewhere)
        assert "lacks numpy, h5py, matplotlib; running with" in r.stderr, r.stderr
        assert os.path.isfile(os.path.join(folder, "plots", "history.png"))
        r = run([python, script, folder], env=dict(clean_env(None), THINFSI_PYTHON_AGAIN="1"),
                cwd=elsewhere, code=2)
        assert f"{python} (Python" in r.stderr, r.stderr
        assert "lacks numpy, h5py, matplotlib" in r.stderr, r.stderr
        assert "apt-get install python3-numpy python3-h5py python3-matplotlib" in r.stderr, r.stderr
        print("a Python without numpy: plot_run.py ran itself again with one that has it; told "
              "not to, it named what it lacks")
    finally:
        shutil.rmtree(tmp)


if __name__ == "__main__":
    main()
