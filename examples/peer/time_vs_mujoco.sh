#!/usr/bin/env bash
# Times roverdyn against the MuJoCo peer (../shared/peers/mujoco) on the same Type-E-like rover,
# flat rigid ground, sphere wheels, 1 ms steps, one core each, alternating A B A B … in one run
# so that the machine's drift hits both alike. A benchmark, not a test.
#
#   examples/peer/time_vs_mujoco.sh [PAIRS]        (default 3 pairs; needs a release build)
#
# MuJoCo comes from PyPI into a virtual environment in a temporary copy of the peer folder
# (its README's set-up). Each pair runs `roverdyn bench` on examples/peer/type_e_like_flat.toml
# (60 s simulated, sampled once) and the peer's `speed.py --variants flat --runs 1` (60 s
# simulated inside one mj_step call), and prints both steps/s and their ratio; the last line
# gives the medians and the load average.
set -euo pipefail
cd "$(dirname "$0")/../.."
pairs="${1:-3}"
peer_src="${PEER_DIR:-../shared/peers/mujoco}"
bin=target/release/roverdyn
[ -x "$bin" ] || cargo build --release -p roverdyn-cli
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp -r "$peer_src" "$work/mujoco" && chmod -R u+w "$work/mujoco"
python3 -m venv "$work/mujoco/.venv"
"$work/mujoco/.venv/bin/pip" install -q -r "$work/mujoco/requirements.txt"
ours=() ; theirs=()
for i in $(seq "$pairs"); do
  a=$(taskset -c 0 "$bin" bench examples/peer/type_e_like_flat.toml | awk '/type_e_like_flat/ {print $5}')
  b=$(cd "$work/mujoco" && .venv/bin/python speed.py --variants flat --runs 1 --wheel-shape sphere \
        --outdir "$work/results" | tail -1 | python3 -c \
        'import json,sys; print(round(json.load(sys.stdin)["results"]["flat"]["steps_per_s_median"]))')
  ours+=("$a"); theirs+=("$b")
  echo "pair $i: roverdyn $a steps/s, MuJoCo $b steps/s, ratio $(python3 -c "print(f'{$a/$b:.2f}')")"
done
python3 - "${ours[*]}" "${theirs[*]}" "$(cut -d' ' -f1-3 /proc/loadavg)" <<'PY'
import statistics, sys
a = [float(x) for x in sys.argv[1].split()]
b = [float(x) for x in sys.argv[2].split()]
r = [x / y for x, y in zip(a, b)]
print(f"median: roverdyn {statistics.median(a):.0f} steps/s, MuJoCo {statistics.median(b):.0f} steps/s, "
      f"ratio {statistics.median(r):.2f} (load average {sys.argv[3]})")
PY
