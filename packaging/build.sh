#!/usr/bin/env bash
# Build SpringLab as a one-folder Linux app with PyInstaller, then lay out the
# desktop integration files beside it:
#
#   bash packaging/build.sh            (from anywhere; needs pip install '.[package]')
#
# Result: dist/springlab/springlab (the program) and dist/springlab/share/
# (the .desktop file, AppStream metainfo, the session MIME type and hicolor icons) ready to copy
# under ~/.local or /usr/local. Set PYTHON to choose the interpreter.
set -euo pipefail

repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo_root"
python_bin="${PYTHON:-python3}"

"$python_bin" -m PyInstaller --version >/dev/null 2>&1 || {
    echo "build: PyInstaller is missing: $python_bin -m pip install '.[package]'" >&2
    exit 1
}

echo "build: pyinstaller packaging/springlab.spec"
"$python_bin" -m PyInstaller --noconfirm --clean --distpath dist --workpath build/pyinstaller \
    packaging/springlab.spec

app="dist/springlab"
share="$app/share"
install -Dm644 packaging/springlab.desktop "$share/applications/springlab.desktop"
install -Dm644 packaging/springlab.metainfo.xml "$share/metainfo/springlab.metainfo.xml"
install -Dm644 packaging/springlab-mime.xml "$share/mime/packages/springlab.xml"
for size in 16 32 48 64 128 256; do
    install -Dm644 "springlab/resources/springlab-$size.png" \
        "$share/icons/hicolor/${size}x${size}/apps/springlab.png"
done
install -Dm644 resources/springlab.svg "$share/icons/hicolor/scalable/apps/springlab.svg"

echo "build: smoke test (offscreen)"
QT_QPA_PLATFORM=offscreen "$app/springlab" --version
QT_QPA_PLATFORM=offscreen "$app/springlab" --list-presets >/dev/null
QT_QPA_PLATFORM=offscreen "$app/springlab" export --preset resonance --png build/smoke.png --size 640x360

echo "build: done: $app ($(du -sh "$app" | cut -f1)); run $app/springlab"
