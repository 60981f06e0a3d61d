#!/usr/bin/env bash
# Times roverdyn against the MuJoCo peer (../shared/peers/mujoco) on the same Type-E-like rover,
# sphere wheels, 1 ms steps, one core each, alternating A B A B … in one run so that the
# machine's drift hits both alike. A benchmark, not a test.
#
#   examples/peer/time_vs_mujoco.sh [PAIRS] [VARIANT…]     (default 3 pairs of flat rough ten)
#
# Variants, as the peer's speed.py has them: `flat` (examples/peer/type_e_like_flat.toml),
# `rough` (the same rover on the peer's heightfield as a DEM) and `ten` (ten rovers on a plane);
# variants.py writes the last two from the first. MuJoCo comes from PyPI into a virtual
# environment in a temporary copy of the peer folder (its README's set-up). Each pair runs
# `roverdyn bench` on the variant (60 s simulated, sampled once) and the peer's
# `speed.py --variants V --runs 1` (60 s simulated inside one mj_step call) and prints both
# steps/s and their ratio; the last lines give the medians and the load average.
set -euo pipefail
cd "$(dirname "$0")/../.."
pairs="${1:-3}"
shift || true
variants=("${@:-flat rough ten}")
read -r -a variants <<< "${variants[*]}"
peer_src="${PEER_DIR:-../shared/peers/mujoco}"
bin=target/release/roverdyn
[ -x "$bin" ] || cargo build --release -p roverdyn-cli
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp -r "$peer_src" "$work/mujoco" && chmod -R u+w "$work/mujoco"
python3 -m venv "$work/mujoco/.venv"
py="$work/mujoco/.venv/bin/python"
"$work/mujoco/.venv/bin/pip" install -q -r "$work/mujoco/requirements.txt"
"$py" examples/peer/variants.py examples/peer/type_e_like_flat.toml "$work/mujoco" "$work"
scenario() { case "$1" in flat) echo examples/peer/type_e_like_flat.toml ;; *) echo "$work/type_e_like_$1.toml" ;; esac; }
summary=()
for v in "${variants[@]}"; do
  file=$(scenario "$v")
  ours=(); theirs=()
  for i in $(seq "$pairs"); do
    a=$(taskset -c 0 "$bin" bench "$file" | awk 'NR > 1 {print $5}')
    b=$(cd "$work/mujoco" && .venv/bin/python speed.py --variants "$v" --runs 1 --wheel-shape sphere \
          --outdir "$work/results" | tail -1 | python3 -c \
          "import json,sys; print(round(json.load(sys.stdin)['results']['$v']['steps_per_s_median']))")
    ours+=("$a"); theirs+=("$b")
    echo "$v pair $i: roverdyn $a steps/s, MuJoCo $b steps/s, ratio $(python3 -c "print(f'{$a/$b:.2f}')")"
  done
  summary+=("$(python3 - "$v" "${ours[*]}" "${theirs[*]}" <<'PY'
import statistics, sys
a = [float(x) for x in sys.argv[2].split()]
b = [float(x) for x in sys.argv[3].split()]
r = [x / y for x, y in zip(a, b)]
print(f"{sys.argv[1]:5s} median: roverdyn {statistics.median(a):.0f} steps/s, "
      f"MuJoCo {statistics.median(b):.0f} steps/s, ratio {statistics.median(r):.2f}")
PY
)")
done
printf '%s\n' "${summary[@]}"
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
