"""Type stubs of a freshly built ``legible._core`` (pybind11-stubgen), run by CMake after the
module links.

Usage: ``python generate_stubs.py MODULE_FILE OUT_DIR`` writes ``OUT_DIR/legible/_core.pyi``.

The module is loaded from MODULE_FILE itself, under the name ``legible._core``, with a bare
package object standing in for ``legible``: the real package's ``__init__`` needs numpy, scipy
and more, which a wheel's isolated build environment lacks, and an already installed
``legible`` must not be the one described.
"""

import importlib.util
import logging
import os
import sys
import types


def main(argv):
    if len(argv) != 2:
        sys.exit("usage: generate_stubs.py MODULE_FILE OUT_DIR")
    module_file, out_dir = argv
    package = types.ModuleType("legible")
    package.__path__ = [os.path.dirname(os.path.abspath(module_file))]
    sys.modules["legible"] = package
    spec = importlib.util.spec_from_file_location("legible._core", module_file)
    core = importlib.util.module_from_spec(spec)
    sys.modules["legible._core"] = core
    spec.loader.exec_module(core)
    package._core = core
    # pybind11-stubgen logs every module at INFO; a build shows warnings only.
    logging.basicConfig(level=logging.WARNING, format="pybind11-stubgen %(levelname)s: %(message)s")
    import pybind11_stubgen
    pybind11_stubgen.main(["legible._core", "-o", out_dir, "--ignore-all-errors"])
    stub = os.path.join(out_dir, "legible", "_core.pyi")
    if not os.path.isfile(stub) or "class Robot" not in open(stub).read():
        sys.exit(f"pybind11-stubgen wrote no usable {stub}")
    text = open(stub).read()
    if "scipy.sparse." in text and "import scipy.sparse" not in text:
        sys.exit(f"{stub} names scipy.sparse without importing it (scipy missing from the build's Python?)")


if __name__ == "__main__":
    main(sys.argv[1:])
