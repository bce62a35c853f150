"""pytest for one suite (a folder under tests/); a run that collects no test fails.

Run as a plain script for tests/luts (numpy only) and inside Blender for tests/blender.
"""

import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
code = pytest.main(["-p", "no:cacheprovider", "--rootdir", ROOT, *sys.argv[1:]])
if code == pytest.ExitCode.NO_TESTS_COLLECTED:
    print("pytest collected no tests: failing the run", file=sys.stderr)
    code = 1
# Leave without the interpreter's and bpy's exit handlers: after a whole suite, bpy's static
# destructors hung on 4.5.15 (pthread_cond_destroy in a GlobalState destructor, every test
# passed) and 4.2.23's glTF exporter crashes the process at exit; the suite's status is pytest's.
sys.stdout.flush()
sys.stderr.flush()
os._exit(int(code))
