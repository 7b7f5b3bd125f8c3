"""PyInstaller's entry script: the same ``main`` as the ``springlab`` command."""

import sys

from springlab.__main__ import main

if __name__ == "__main__":
    sys.exit(main())
