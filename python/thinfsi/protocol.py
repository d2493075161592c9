"""The bindings of proto/*.proto: coupling_pb2 (the coupling protocol, docs/protocol.md) and the
case schemas, as the subpackage thinfsi._proto.

protoc generates them at build time (python/generate_bindings.py): the build writes them into
<build>/python/thinfsi/_proto, `pip install ./python` and the CMake install put them inside the
installed package. `load` takes them from, in this order:
  1. the folders it is given (e.g. a solver's --proto-dir) and $THINFSI_PYTHON_PROTO_DIR, each
     either a folder holding thinfsi/_proto (the build's <build>/python) or a _proto folder itself;
  2. the package's own thinfsi/_proto (an installed or built package);
  3. for the package's source in a checkout (python/thinfsi), the checkout's build/python.
Needs Debian's python3-protobuf.
"""
import importlib
import importlib.util
import os
import sys

PACKAGE = "thinfsi._proto"


class BindingsNotFound(ImportError):
    """No generated bindings where they were looked for; the message lists the places."""


def _proto_folder(d):
    """The _proto folder that `d` is or holds, or None."""
    for f in (os.path.join(d, "thinfsi", "_proto"), d):
        if os.path.isfile(os.path.join(f, "__init__.py")) and os.path.isfile(
                os.path.join(f, "coupling_pb2.py")):
            return os.path.abspath(f)
    return None


def search_path(extra=()):
    """The folders `load` looks in, in order (they need not exist)."""
    here = os.path.dirname(os.path.abspath(__file__))
    dirs = [d for d in extra if d]
    env = os.environ.get("THINFSI_PYTHON_PROTO_DIR")
    if env:
        dirs.append(env)
    dirs.append(os.path.join(here, "_proto"))
    dirs.append(os.path.join(here, "..", "..", "build", "python"))
    return [os.path.normpath(d) for d in dirs]


def _activate(folder):
    """Makes `folder` the package thinfsi._proto (unless one is imported already)."""
    current = sys.modules.get(PACKAGE)
    if current is not None:
        return
    spec = importlib.util.spec_from_file_location(
        PACKAGE, os.path.join(folder, "__init__.py"), submodule_search_locations=[folder])
    module = importlib.util.module_from_spec(spec)
    sys.modules[PACKAGE] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        del sys.modules[PACKAGE]
        raise


def load(name="coupling", extra=()):
    """The module thinfsi._proto.<name>_pb2 (default: the coupling protocol)."""
    try:
        runtime = importlib.util.find_spec("google.protobuf")
    except ImportError:  # no package google at all
        runtime = None
    if runtime is None:
        raise ImportError(f"{sys.executable} has no protobuf runtime (the module google.protobuf): "
                          "apt-get install python3-protobuf, or use /usr/bin/python3")
    if PACKAGE not in sys.modules:
        places = search_path(extra)
        folder = next((f for f in map(_proto_folder, places) if f), None)
        if folder is None:
            raise BindingsNotFound(
                "the protocol bindings (thinfsi/_proto/coupling_pb2.py) are in none of "
                + ", ".join(places) + ": build the project (cmake --build build; they are "
                "generated into <build>/python) and pass that folder (--proto-dir or "
                "THINFSI_PYTHON_PROTO_DIR), or install the package (pip install ./python)")
        _activate(folder)
    return importlib.import_module(f"{PACKAGE}.{name}_pb2")


def location():
    """The folder the bindings were loaded from (after `load`), or None."""
    module = sys.modules.get(PACKAGE)
    return list(module.__path__)[0] if module is not None else None
