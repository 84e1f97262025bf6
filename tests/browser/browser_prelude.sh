# SPDX-License-Identifier: MIT
# Sourced by the browser tests' scripts (run_check.sh, run_designer.sh) with $here set to
# tests/browser: exits 77 (CTest skip) when node or Debian's chromium is absent, and
# installs the pinned playwright-core (npm ci from package-lock.json, never a browser)
# when node_modules is missing. Sets $chromium.
chromium=${VOLSIG_CHROMIUM:-/usr/bin/chromium}
if ! command -v node >/dev/null 2>&1; then
    echo "browser test skipped: node is not on PATH (scripts/install-deps installs nodejs)"
    exit 77
fi
if [ ! -x "$chromium" ]; then
    echo "browser test skipped: $chromium is absent (scripts/install-deps installs chromium)"
    exit 77
fi
if [ ! -d "$here/node_modules/playwright-core" ]; then
    echo "installing playwright-core (package-lock.json) in $here"
    # playwright-core downloads no browser; the variable makes sure of it.
    (cd "$here" && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund)
fi
