#!/usr/bin/python3
"""Pictures of a coupled run's output folder (docs/plots.md): plot_run.py RUN_DIR [options]
(--help lists them). The code is the package's thinfsi.plot (python/thinfsi/plot/), taken from
this checkout's python/ or, without one, from wherever the package is installed. Needs numpy,
h5py and matplotlib: run by a Python without them, it runs itself again with one that has them
(Debian's /usr/bin/python3) or says which interpreter lacks what.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "python"))
try:
    from thinfsi import interpreter
except ImportError:
    print("plot_run: error: the thinfsi package is neither in this checkout's python/ nor "
          "installed for " + sys.executable + ": pip install --no-build-isolation ./python "
          "(python/README.md)", file=sys.stderr)
    sys.exit(2)
interpreter.require("plot_run", ["numpy", "h5py", "matplotlib"])
from thinfsi.plot.cli import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
