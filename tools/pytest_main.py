"""pytest inside Blender; a run that collects no test fails (pytest's exit code 5)."""

import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
code = pytest.main(["-p", "no:cacheprovider", "--rootdir", ROOT, os.path.join(ROOT, "tests"),
                    *sys.argv[1:]])
if code == pytest.ExitCode.NO_TESTS_COLLECTED:
    print("pytest collected no tests: failing the run", file=sys.stderr)
    code = 1
sys.exit(int(code))
