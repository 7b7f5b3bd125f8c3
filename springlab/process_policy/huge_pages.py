"""numpy's huge-page advice kept off malloc's heap: the ``springlab`` command's policy.

numpy advises the kernel to back every array of 4 MiB or more with
transparent huge pages (``madvise(MADV_HUGEPAGE)``). Arrays of that size
mostly come from malloc's heaps: glibc serves blocks up to 32 MiB from the
heap (the main one or a worker thread's arena) once a block that large was
freed. The advice outlives the array: that stretch of the heap stays marked,
later small blocks there are faulted in 2 MiB at a time, and the pages the
idle release (``idle_memory``) gives back are filled again by the kernel's
``khugepaged``. In the long GUI soak that kept 20 to 40 MB resident in
heaps that malloc reported as free. The command turns the advice off; a
kernel that does not use huge pages (or ``NUMPY_MADVISE_HUGEPAGE`` set by
the user, which wins) makes this a no-op.

It is a setting of the whole process, so only the command line and the test
session call it; a window built in a notebook leaves numpy's setting alone.
"""

from __future__ import annotations

import os

import numpy as np

__all__ = ["keep_arrays_off_huge_pages", "ENVIRONMENT"]

#: numpy's own switch, read when numpy is imported; a choice the user made there is kept.
ENVIRONMENT = "NUMPY_MADVISE_HUGEPAGE"


def keep_arrays_off_huge_pages() -> bool:
    """Stop numpy advising huge pages for new arrays, unless the user chose with ``NUMPY_MADVISE_HUGEPAGE``.

    Returns whether numpy advises them from now on.
    """
    multiarray = _multiarray()
    if not os.environ.get(ENVIRONMENT, "").strip():  # numpy applied a user's choice when it was imported
        multiarray._set_madvise_hugepage(False)
    return bool(multiarray._get_madvise_hugepage())


def _multiarray():
    """numpy's module with the runtime form of ``NUMPY_MADVISE_HUGEPAGE`` (numpy is imported long before the
    command starts): ``numpy._core`` in numpy 2, ``numpy.core`` before."""
    core = getattr(np, "_core", None)
    return (core if core is not None else np.core).multiarray
