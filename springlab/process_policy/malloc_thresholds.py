"""Fixed malloc thresholds for the ``springlab`` command's process (glibc only).

glibc slides its mmap threshold up to the largest block freed (up to
32 MiB), and its trim threshold to twice that: after the first large array,
arrays of up to 32 MiB come from the heaps, and a worker thread's heap keeps
up to 64 MiB of freed space, which ``malloc_trim`` does not give back (it
trims only the main heap's top). The engine's two pool threads each grew
such a heap: in 1,500-action soaks of seed 23, 28 to 58 MB of their freed
space stayed resident (RSS +28 to +51 MB after the warm-up). With arrays of
``MMAP_THRESHOLD`` or more in mappings of their own (unmapped when freed)
and heaps trimmed past ``TRIM_THRESHOLD``, the same soaks grew +4.6 and
+7.4 MB; a 4-s recording took 7 % more page faults. A user's
``MALLOC_MMAP_THRESHOLD_`` or ``MALLOC_TRIM_THRESHOLD_`` is kept.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
import sys

__all__ = ["fix_malloc_thresholds", "glibc_mallopt", "MMAP_THRESHOLD", "TRIM_THRESHOLD"]

#: Blocks this large or larger get a mapping of their own.
MMAP_THRESHOLD = 4 * 2**20
#: A heap's free top beyond this goes back to the system when a block is freed.
TRIM_THRESHOLD = 8 * 2**20
_M_TRIM_THRESHOLD = -1
_M_MMAP_THRESHOLD = -3
_USER_CHOICES = ("MALLOC_MMAP_THRESHOLD_", "MALLOC_TRIM_THRESHOLD_")


def fix_malloc_thresholds() -> bool:
    """Set glibc's mmap and trim thresholds (not sliding from then on); False where not glibc or the user chose."""
    if any(os.environ.get(name) for name in _USER_CHOICES):
        return False
    mallopt = glibc_mallopt()
    if mallopt is None:
        return False
    return bool(mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD)) and bool(mallopt(_M_TRIM_THRESHOLD, TRIM_THRESHOLD))


def glibc_mallopt():
    """glibc's ``mallopt(param, value)``, or ``None`` where the C library is not glibc."""
    if not sys.platform.startswith("linux"):
        return None
    try:
        mallopt = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6").mallopt
    except (OSError, AttributeError):  # not glibc (e.g. musl)
        return None
    mallopt.argtypes = [ctypes.c_int, ctypes.c_int]
    return mallopt
