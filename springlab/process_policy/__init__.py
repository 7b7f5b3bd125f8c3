"""Process-wide policies of the ``springlab`` command: only its entry point installs them.

Collecting cycles in the GUI thread (``gui_thread_gc``), handing freed heap
back to the system when idle (``idle_memory``), keeping numpy's arrays off
huge pages (``huge_pages``), fixing malloc's thresholds
(``malloc_thresholds``), keeping to one malloc arena (``malloc_arenas``) and
taking Python's objects from malloc (``object_allocator``) change the whole process, so a
window built in a notebook or another program never installs them; the
command line (``springlab.cli``) and the test session do.
"""
