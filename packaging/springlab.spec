# PyInstaller spec: SpringLab as a one-folder Linux app in dist/springlab/.
#
#     bash packaging/build.sh          (or: pyinstaller --noconfirm packaging/springlab.spec)
#
# Notes on what the analysis cannot see by itself:
# - springlab.app.shell.features is discovered at run time with pkgutil.iter_modules,
#   so every feature module is listed as a hidden import, and the package's own
#   .py files are shipped beside the bytecode ("pyz+py"): pkgutil can then list
#   them, and numba's cache=True needs the source file to find its cache.
# - numba and llvmlite: the hooks of pyinstaller-hooks-contrib collect most of
#   it; llvmlite's shared library is added explicitly so a hook change can't drop it.
# - The icon PNG/SVG files and the sample recording are package data, read with importlib.resources.
# - scipy.optimize is imported inside springlab.model.fit (only when a fit runs); it is listed so
#   the frozen app can fit.
# ruff: noqa: F821  (Analysis, PYZ, EXE, COLLECT and SPECPATH are PyInstaller's)

import os

from PyInstaller.utils.hooks import collect_data_files, collect_dynamic_libs, collect_submodules

ROOT = os.path.abspath(os.path.join(SPECPATH, ".."))

hiddenimports = (
    collect_submodules("springlab.app.shell.features")
    + collect_submodules("springlab")
    + collect_submodules("numba.core.typing")
    + collect_submodules("numba.np")
    + ["PySide6.QtSvg", "llvmlite.binding", "scipy.optimize"]
)
datas = collect_data_files("springlab", includes=["resources/*"])
binaries = collect_dynamic_libs("llvmlite")

a = Analysis(
    [os.path.join(SPECPATH, "launch_springlab.py")],
    pathex=[ROOT],
    binaries=binaries,
    datas=datas,
    hiddenimports=hiddenimports,
    excludes=["tkinter", "matplotlib", "IPython", "pytest", "hypothesis", "PyQt5", "PyQt6", "PySide2"],
    module_collection_mode={"springlab": "pyz+py"},
    noarchive=False,
)
pyz = PYZ(a.pure)
exe = EXE(
    pyz,
    a.scripts,
    [],
    exclude_binaries=True,
    name="springlab",
    console=True,  # a terminal-friendly command too: --help, --list-presets, export
)  # (no icon= here: on Linux the icon comes from the .desktop file and the window sets its own)
coll = COLLECT(exe, a.binaries, a.datas, strip=False, upx=False, name="springlab")
