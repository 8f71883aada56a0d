"""Import pybullet without its build banner.

pybullet's C extension writes "pybullet build time: ..." to the process's
stderr when it loads, which would interleave with the progress bar and the
results of every command. The first import therefore happens here, with
file descriptors 1 and 2 pointed at /dev/null for its duration.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import sys


def _import_quietly() -> None:
    if "pybullet" in sys.modules:
        return
    sys.stdout.flush()
    sys.stderr.flush()
    try:
        saved = [os.dup(1), os.dup(2)]
    except OSError:  # no usable descriptors: nothing to protect
        import pybullet

        return
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        os.dup2(devnull, 2)
        import pybullet  # noqa: F401
    finally:
        with contextlib.suppress(OSError, AttributeError):
            ctypes.CDLL(None).fflush(None)  # drain C stdio while it still points at /dev/null
        for fd, copy in zip((1, 2), saved):
            os.dup2(copy, fd)
            os.close(copy)
        os.close(devnull)


_import_quietly()
