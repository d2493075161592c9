import sys

from .. import interpreter

interpreter.require("analyze_flexible", ["numpy", "h5py", "matplotlib"])
from .cli import main  # noqa: E402

sys.exit(main())
