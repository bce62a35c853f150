"""Writing outputs: to a temporary name beside the target, then renamed over it, so that a
failed write never leaves a half-written file in place of a good one."""

import os
import tempfile


def atomic_write(path, data):
    """Write ``data`` (bytes or str) to ``path``, creating its folder if needed."""
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=folder, suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data.encode("utf-8") if isinstance(data, str) else data)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
