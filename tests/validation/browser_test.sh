#!/usr/bin/env bash
# Label `validation`: the report renders in a real browser. Writes the reduced-matrix report,
# opens it in headless Chromium, takes a screenshot (must not be blank) and reads the page's own
# figure check from the DOM (every figure must have drawn content).
# Usage: browser_test.sh IHI_EXECUTABLE SOURCE_DIR WORK_DIR
set -euo pipefail
IHI=$1
SRC=$2
WORK=$3
CASES="straight_v010,straight_v030,straight_v060,straight_v030_35kpa,turn_r10_v030,turn_r50_v030,drift_r10_v030_m10,drift_r10_v030_p00,drift_r10_v030_p20,pure_sway_v060,pure_yaw_v060"
CHROME=$(command -v chromium || command -v chromium-browser || command -v google-chrome || true)
if [ -z "$CHROME" ]; then
    echo "browser_test: Chromium not found (Debian: apt-get install chromium)" >&2
    exit 1
fi
rm -rf "$WORK"
mkdir -p "$WORK"
"$IHI" validate --quick --matrix "$SRC/validation/terry_fox" --cases "$CASES" -o "$WORK/report"
URL="file://$WORK/report/report.html"
FLAGS=(--headless --no-sandbox --disable-gpu --hide-scrollbars --user-data-dir="$WORK/profile" --no-first-run)
timeout 120 "$CHROME" "${FLAGS[@]}" --window-size=1360,6200 --screenshot="$WORK/screenshot.png" "$URL" >/dev/null 2>"$WORK/chromium.log" || {
    cat "$WORK/chromium.log" >&2
    exit 1
}
python3 "$SRC/tests/validation/png_check.py" "$WORK/screenshot.png" 0.01
timeout 120 "$CHROME" "${FLAGS[@]}" --virtual-time-budget=5000 --dump-dom "$URL" >"$WORK/dom.html" 2>>"$WORK/chromium.log"
N=$(( $(grep -o 'class="figure"' "$WORK/report/report.html" | wc -l) + 1 ))
if ! grep -q "data-figures-ok=\"$N/$N\"" "$WORK/dom.html"; then
    echo "browser_test: not every figure has drawn content:" >&2
    grep -o 'figure check: [^<]*' "$WORK/dom.html" | head -1 >&2
    exit 1
fi
grep -o 'figure check: [^<]*' "$WORK/dom.html" | head -1
echo "browser_test: ok ($WORK/screenshot.png)"
