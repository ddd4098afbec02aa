#!/usr/bin/env bash
# Headless Chromium for the browser tests (tests/browser, `make test-all`), from the
# system's packages where none is on PATH: Debian's `chromium` (apt-get, as root).
# An executable $CHROMIUM is taken as it is (tenseg.view.screenshot.find_chromium tries it
# first). Prints the browser it found or installed; fails with one line saying why otherwise.
set -euo pipefail

found() {
    local name
    for name in chromium chromium-browser; do
        if command -v "$name" >/dev/null 2>&1; then
            command -v "$name"
            return 0
        fi
    done
    return 1
}

if [ -n "${CHROMIUM:-}" ] && [ -x "$CHROMIUM" ]; then
    echo "chromium: $CHROMIUM (\$CHROMIUM)"
    exit 0
fi
if exe=$(found); then
    echo "chromium: $exe"
    exit 0
fi
if ! command -v apt-get >/dev/null 2>&1; then
    echo "error: no chromium on PATH and no apt-get to install it: install Chromium with the system's package manager (or set \$CHROMIUM to its path)" >&2
    exit 1
fi
if [ "$(id -u)" -ne 0 ]; then
    echo "error: no chromium on PATH; installing it needs root: run 'sudo apt-get install -y chromium' (or set \$CHROMIUM to its path)" >&2
    exit 1
fi
log=$(mktemp "${TMPDIR:-/tmp}/install-chromium.XXXXXX")
if ! { apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y chromium; } >"$log" 2>&1; then
    echo "error: apt-get could not install chromium (last line: $(tail -n 1 "$log")); the full log is $log" >&2
    exit 1
fi
rm -f "$log"
if ! exe=$(found); then
    echo "error: apt-get installed chromium but no chromium is on PATH" >&2
    exit 1
fi
echo "chromium: $exe (installed)"
