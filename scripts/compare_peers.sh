#!/usr/bin/env bash
# Times flapsynth's linkage solver against pylinkage's on one four-bar, and prints both rates
# in crank steps per second and their ratio. Not run by CI: it installs pylinkage from PyPI
# into a temporary virtual environment (removed on exit) and builds a release example.
#
#   scripts/compare_peers.sh
#
# The four-bar: crank 15, coupler 29, rocker 30, ground 42. Crank pivot O2 at the origin, rocker
# pivot O4 at (42, 0), the joint B on the side of +y (the open circuit). Both place it at 360
# crank steps a turn over whole turns; each side runs a warm-up, then several repeats, and
# keeps the best.
#
# Frames. pylinkage: millimetres (it has no units; any consistent length works), x right,
# y up; its crank's angle counter-clockwise from +x. flapsynth: metres, the same axes, with
# the ground line O2 -> O4 along +x (ground angle 0), so its crank angle (counter-clockwise
# from the ground line) is pylinkage's crank angle, and a rocker direction O4 -> B, atan2 of
# its components, is the same angle in both. Only the lengths differ, by a factor 1000,
# which no angle sees. The check: the rocker's angle at crank angle 0 from each, in degrees,
# agree to 1e-9 deg (by hand: 180 - acos(788/1620) = 119.1055 deg).
#
# pylinkage's path: Linkage.step_fast, its numba-compiled loop over the whole simulation
# (numba installed with the pylinkage[numba] extra; without numba it runs the same loop as
# plain Python and says so). It stores every position it places in an array, so it is called
# on blocks of CHUNK_TURNS turns to bound that array; flapsynth's sweep hands each pose to a
# closure and stores nothing. pylinkage places 4 points a step (O2, O4, the crank pin, B);
# flapsynth's four-bar places 5 (also the wing point T on the rocker).
#
# Environment (each optional):
#   PYLINKAGE_TURNS   turns per pylinkage repeat        (default 1000: 360,000 steps)
#   FLAPSYNTH_TURNS   turns per flapsynth repeat        (default 20000: 7,200,000 steps)
#   REPEATS           timed repeats of each             (default 5)
#   CHUNK_TURNS       turns per step_fast call          (default 100)
#   PYLINKAGE_SPEC    what pip installs                 (default "pylinkage[numba]")
set -euo pipefail

pylinkage_turns="${PYLINKAGE_TURNS:-1000}"
flapsynth_turns="${FLAPSYNTH_TURNS:-20000}"
repeats="${REPEATS:-5}"
chunk_turns="${CHUNK_TURNS:-100}"
pylinkage_spec="${PYLINKAGE_SPEC:-pylinkage[numba]}"
for option in PYLINKAGE_TURNS FLAPSYNTH_TURNS REPEATS CHUNK_TURNS; do
    value="${!option:-1}"
    if ! [[ "$value" =~ ^[1-9][0-9]{0,6}$ ]]; then
        echo "compare_peers.sh: $option: '$value' is not a whole number 1..=9999999" >&2
        exit 2
    fi
done
if [ "$repeats" -gt 100 ]; then
    echo "compare_peers.sh: REPEATS: at most 100" >&2
    exit 2
fi
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

work_dir="$(mktemp -d)"
# Removes only the directory made here.
trap 'rm -rf -- "$work_dir"' EXIT

python3 -m venv "$work_dir/venv"
python="$work_dir/venv/bin/python"
if ! "$python" -m pip install --quiet --disable-pip-version-check "$pylinkage_spec" \
    >"$work_dir/pip.log" 2>&1; then
    if [ "$pylinkage_spec" = "pylinkage[numba]" ] \
        && "$python" -m pip install --quiet --disable-pip-version-check pylinkage \
            >>"$work_dir/pip.log" 2>&1; then
        echo "numba did not install; pylinkage runs as plain Python" >&2
    else
        echo "compare_peers.sh: pip could not install $pylinkage_spec: PyPI is not reachable" \
            "from here, or the package is not there. pip said:" >&2
        tail -n 5 "$work_dir/pip.log" >&2
        exit 1
    fi
fi

cat >"$work_dir/time_pylinkage.py" <<'PYTHON'
"""Times pylinkage's Linkage.step_fast on the four-bar; prints one line of JSON."""
import json
import math
import sys
import time

import pylinkage
from pylinkage._numba_compat import HAS_NUMBA
from pylinkage.actuators import Crank
from pylinkage.components import Ground
from pylinkage.dyads import RRRDyad
from pylinkage.simulation import Linkage

STEPS_PER_TURN = 360
STEP = math.tau / STEPS_PER_TURN
turns, repeats, chunk_turns = (int(a) for a in sys.argv[1:4])


def four_bar():
    """The four-bar, its crank one step before angle 0, so the first step places angle 0."""
    o2 = Ground(0.0, 0.0, name="O2")
    o4 = Ground(42.0, 0.0, name="O4")
    crank = Crank(anchor=o2, radius=15.0, angular_velocity=STEP, initial_angle=-STEP, name="A")
    # B starts from a hint above the ground line: the open circuit, kept by nearest solution.
    joint = RRRDyad(crank.output, o4, distance1=29.0, distance2=30.0, x=30.0, y=25.0, name="B")
    return Linkage([o2, o4, crank, joint], name="four-bar")


first = four_bar().step_fast(iterations=STEPS_PER_TURN)
a, b = first[0][2], first[0][3]
crank_deg = math.degrees(math.atan2(a[1], a[0]))
rocker_deg = math.degrees(math.atan2(b[1] - 0.0, b[0] - 42.0))

linkage = four_bar()
chunk = min(chunk_turns, turns)
calls, rest = divmod(turns, chunk)
linkage.step_fast(iterations=STEPS_PER_TURN * chunk)  # warm-up: compiles the loop
best = math.inf
for _ in range(repeats):
    started = time.perf_counter()
    for _ in range(calls):
        linkage.step_fast(iterations=STEPS_PER_TURN * chunk)
    if rest:
        linkage.step_fast(iterations=STEPS_PER_TURN * rest)
    best = min(best, time.perf_counter() - started)
print(json.dumps({
    "version": pylinkage.__version__,
    "numba": HAS_NUMBA,
    "turns": turns,
    "best_seconds": best,
    "steps_per_second": turns * STEPS_PER_TURN / best,
    "crank_angle_deg": crank_deg,
    "rocker_angle_at_crank_0_deg": rocker_deg,
}))
PYTHON

echo "pylinkage: $pylinkage_turns turns x 360 steps, best of $repeats (after a warm-up)" >&2
pylinkage_line="$("$python" "$work_dir/time_pylinkage.py" "$pylinkage_turns" "$repeats" "$chunk_turns")"
echo "flapsynth: $flapsynth_turns turns x 360 steps, best of $repeats (after a warm-up)" >&2
flapsynth_line="$(cd "$repo" && cargo run --quiet --release --example four_bar_turns -- \
    --turns "$flapsynth_turns" --repeats "$repeats")"

"$python" - "$pylinkage_line" "$flapsynth_line" <<'PYTHON'
import json
import sys

peer, ours = (json.loads(line) for line in sys.argv[1:3])
print(f"pylinkage {peer['version']} (numba: {'yes' if peer['numba'] else 'no'}): "
      f"{peer['steps_per_second']:,.0f} steps/s ({peer['turns']} turns in {peer['best_seconds']:.4f} s)")
print(f"flapsynth: {ours['steps_per_second']:,.0f} steps/s "
      f"({ours['turns']} turns in {ours['best_seconds']:.4f} s)")
print(f"ratio flapsynth / pylinkage: {ours['steps_per_second'] / peer['steps_per_second']:.1f}")
gap = abs(peer["rocker_angle_at_crank_0_deg"] - ours["rocker_angle_at_crank_0_deg"])
print(f"rocker angle at crank angle 0 (pylinkage's crank at {peer['crank_angle_deg']:.3g} deg): "
      f"pylinkage {peer['rocker_angle_at_crank_0_deg']:.12f} deg, "
      f"flapsynth {ours['rocker_angle_at_crank_0_deg']:.12f} deg, difference {gap:.1e} deg")
if gap > 1e-9:
    print("the two poses differ by more than 1e-9 deg", file=sys.stderr)
    sys.exit(1)
print("the poses agree to 1e-9 deg")
PYTHON
