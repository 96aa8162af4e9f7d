"""Writing files atomically (dwell.report's figures and report.html, SweepResult.write).

Standard library only: dwell.report imports it where `_dwell` is not built.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Callable


def _umask() -> int:
    try:  # Linux >= 4.7; does not touch the process-wide umask
        with open("/proc/self/status", encoding="ascii") as f:
            for line in f:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def write_atomically(path: "str | os.PathLike", write: Callable[[Path], None]) -> None:
    """Calls write(temporary) for a new file next to `path`, then renames it to `path`:
    an interrupted write never leaves a half file. The file gets the mode a plainly
    created one would (0o666 & ~umask), not mkstemp's 0o600."""
    path = Path(path)
    fd, name = tempfile.mkstemp(prefix=f"{path.name}.tmp-", dir=path.parent)
    temporary = Path(name)
    try:
        os.fchmod(fd, 0o666 & ~_umask())
        os.close(fd)
        fd = -1
        write(temporary)
        os.replace(temporary, path)
    finally:
        if fd >= 0:
            os.close(fd)
        if temporary.exists():
            temporary.unlink()
