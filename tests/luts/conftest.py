"""The luts tests run in plain Python (./dev test starts them without Blender)."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # the references beside the tests


def pytest_configure(config):
    config.addinivalue_line("markers", "slow: a full bake; left out of ./dev mutate")
