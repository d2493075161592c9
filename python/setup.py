"""The package's build hook: `pip install ./python` generates the protocol bindings
(thinfsi/_proto, from ../proto/*.proto or $THINFSI_PROTO_DIR, with protoc) into the package it
builds. Everything else is in pyproject.toml."""
import os
import sys

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = os.path.dirname(os.path.abspath(__file__))


class BuildWithBindings(build_py):
    def run(self):
        super().run()
        sys.path.insert(0, HERE)
        import generate_bindings

        proto_dir = os.environ.get("THINFSI_PROTO_DIR") or os.path.join(HERE, "..", "proto")
        out = os.path.join(self.build_lib, "thinfsi", "_proto")
        try:
            generate_bindings.generate(proto_dir, out)
        except generate_bindings.GenerationError as e:
            sys.exit(f"thinfsi: {e}")


setup(cmdclass={"build_py": BuildWithBindings})
