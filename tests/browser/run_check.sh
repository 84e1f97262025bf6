#!/bin/sh
# SPDX-License-Identifier: MIT
# CTest StudyReport.browser: writes a small study report (sections 1 and 5) and opens it
# in Debian's headless Chromium through playwright-core (check_report.mjs): no console
# or page errors, nothing requested from outside the folder, every image loaded.
# Exit 77 (CTest skip) only when node or /usr/bin/chromium is absent; installs the pinned
# playwright-core (npm ci, never a browser) when tests/browser/node_modules is missing.
#   sh tests/browser/run_check.sh VOLSIG REPORT_DIR
# $VOLSIG_REPORT_SCREENSHOT=FILE.png also saves a full-page screenshot.
set -eu

if [ $# -ne 2 ]; then
    echo "usage: run_check.sh VOLSIG REPORT_DIR" >&2
    exit 2
fi
volsig=$1
report=$2
here=$(cd "$(dirname "$0")" && pwd)
. "$here/browser_prelude.sh"

rm -rf "$report"
"$volsig" study sphere --quick --only 1,5 -o "$report" -q
if [ -n "${VOLSIG_REPORT_SCREENSHOT:-}" ]; then
    node "$here/check_report.mjs" "$report" --screenshot "$VOLSIG_REPORT_SCREENSHOT"
else
    node "$here/check_report.mjs" "$report"
fi
