"""Run the pytest suite in-tree: python3 run_suite.py path/to/librotkit.so [data dir]

Sets ROTKIT_LIBRARY (the in-tree test's library; an installed package loads
its bundled copy) and puts python/ first on sys.path. Exits 77 (ctest's
SKIP_RETURN_CODE) when numpy or pytest is missing."""
import os
import sys

try:
    import numpy  # noqa: F401
    import pytest
except ImportError as e:
    print("SKIP: %s (%s): the Python suite needs numpy and pytest" % (e, sys.executable))
    sys.exit(77)

here = os.path.dirname(os.path.abspath(__file__))
if len(sys.argv) > 1:
    os.environ["ROTKIT_LIBRARY"] = os.path.abspath(sys.argv[1])
if len(sys.argv) > 2:
    os.environ["ROTKIT_DATA_FR1"] = os.path.abspath(sys.argv[2])
sys.path.insert(0, os.path.dirname(here))
sys.exit(pytest.main(["-q", "-p", "no:cacheprovider", here]))
