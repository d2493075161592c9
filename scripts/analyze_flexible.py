#!/usr/bin/python3
"""The analysis of a finished run of the paper's flexible case (docs/plots.md, "The flexible
case"; docs/validation.md): analyze_flexible.py RUN_DIR [--summary] [--no-frames] [--no-gif]
[--window x0,x1,y0,y1] (--help says more). The code is the package's thinfsi.flexible
(python/thinfsi/flexible/), taken from this checkout's python/ or, without one, from wherever the
package is installed. Needs numpy, h5py and matplotlib: run by a Python without them, it runs
itself again with one that has them (Debian's /usr/bin/python3) or says which interpreter lacks
what.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "python"))
try:
    from thinfsi import interpreter
except ImportError:
    print("analyze_flexible: error: the thinfsi package is neither in this checkout's python/ "
          "nor installed for " + sys.executable + ": pip install --no-build-isolation ./python "
          "(python/README.md)", file=sys.stderr)
    sys.exit(2)
interpreter.require("analyze_flexible", ["numpy", "h5py", "matplotlib"])
from thinfsi.flexible.cli import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
