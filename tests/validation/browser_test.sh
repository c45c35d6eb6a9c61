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
"$IHI" validate --quick --checks --matrix "$SRC/validation/terry_fox" --cases "$CASES" -o "$WORK/report"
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
# Legends outside the plot frames and markers inside them, as the browser renders them.
NF=$(( N - 1 ))
if ! grep -q "data-legends-ok=\"$NF/$NF\"" "$WORK/dom.html"; then
    echo "browser_test: a legend overlaps its plot or a marker is clipped:" >&2
    grep -o 'data-legends-[a-z]*="[^"]*"' "$WORK/dom.html" >&2
    exit 1
fi
# channel.svg of a short run: axes in metres, a scale bar, the ice edge; the screenshot must not be blank.
printf '[ship]\nhull = "%s"\n[manoeuvre]\ntype = "straight"\nspeed = 0.3\nduration = 25\n[simulation]\ndt = 0.01\n[output]\nsteady_from = 20\n' \
    "$SRC/hulls/terry_fox_model.toml" > "$WORK/straight.toml"
"$IHI" run "$WORK/straight.toml" -o "$WORK/run" -q
timeout 120 "$CHROME" "${FLAGS[@]}" --window-size=1000,1000 --screenshot="$WORK/channel.png" "file://$WORK/run/channel.svg" >/dev/null 2>>"$WORK/chromium.log"
python3 "$SRC/tests/validation/png_check.py" "$WORK/channel.png" 0.01
for k in 'class="scale-bar"' 'class="ice-edge"' 'x \[m\]'; do
    grep -q "$k" "$WORK/run/channel.svg" || { echo "browser_test: channel.svg lacks $k" >&2; exit 1; }
done
echo "browser_test: ok ($WORK/screenshot.png, $WORK/channel.png)"
