#!/usr/bin/env bash
# Issue #3's convergence requirement, run: the DEM stage with default settings must reach equilibrium for one size
# and for 1:3 mixtures, from Φ1 = 0.45 to 0.70, at κ from 1e3 to 1e5, with no per-run tuning. Each case is a plain
# job (only the system, the seeding and κ set; every [dem] key at its default) run for SAMPLES samples; the table
# lists whether each sample equilibrated, its steps, τ, Φ*, z* and rattler fraction.
# Usage: bench/convergence_matrix.sh [OUTDIR (default a temporary folder)] [SAMPLES (default 2)]
# Env:   PHISTAR (default build/app/phistar); RANKS (default 1): ranks per sample (the samples run one after the
#        other either way).
set -euo pipefail

out=${1:-$(mktemp -d /tmp/phistar_matrix.XXXXXX)}
samples=${2:-2}
phistar=${PHISTAR:-build/app/phistar}
ranks=${RANKS:-1}
[ -x "$phistar" ] || { echo "$0: no $phistar (build first, or set PHISTAR)" >&2; exit 2; }
mkdir -p "$out"
echo "jobs, logs and outputs in $out" >&2

# name | [system] lines | [placement] + [agitation] lines
cases=(
  "mono-0.45|n = 1372|[placement]\nkind = \"fcc\"\nphi = 0.45\n[agitation]\nmode = \"mix\"\ncollisions_per_grain = 50"
  "mono-0.60|n = 1372|[placement]\nkind = \"random\"\nphi = 0.05\n[agitation]\nmode = \"grow\"\nphi = 0.60\ncollisions_per_grain = 100"
  "binary-0.45|n = 700\nsize_ratio = 3.0\nlarge_fraction = 0.5|[placement]\nkind = \"random\"\nphi = 0.05\n[agitation]\nmode = \"grow\"\nphi = 0.45\ncollisions_per_grain = 20"
  "binary-0.60|n = 700\nsize_ratio = 3.0\nlarge_fraction = 0.5|[placement]\nkind = \"random\"\nphi = 0.05\n[agitation]\nmode = \"grow\"\nphi = 0.60\ncollisions_per_grain = 100"
  "binary-0.70|n = 700\nsize_ratio = 3.0\nlarge_fraction = 0.5|[placement]\nkind = \"random\"\nphi = 0.05\n[agitation]\nmode = \"grow\"\nphi = 0.70\ncollisions_per_grain = 2000"
)

echo "| case | κ | sample | equilibrated | steps | τ | Φ* | z* | rattlers | wall s |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for c in "${cases[@]}"; do
  IFS='|' read -r name system seeding <<< "$c"
  for kappa in 1e3 1e4 1e5; do
    job="$out/$name-k$kappa.toml"
    printf '[job]\nname = "%s-k%s"\nseed = 1\n[system]\n%b\n%b\n[dem]\nstiffness = %s\n[series]\nsamples = %s\n' \
      "$name" "$kappa" "$system" "$seeding" "$kappa" "$samples" > "$job"
    if [ "$ranks" -gt 1 ]; then
      mpirun -np "$ranks" --oversubscribe "$phistar" run "$job" -o "$out/$name-k$kappa" > "$out/$name-k$kappa.log" 2>&1 || true
    else
      "$phistar" run "$job" -o "$out/$name-k$kappa" > "$out/$name-k$kappa.log" 2>&1 || true
    fi
    for ((k = 0; k < samples; ++k)); do
      result=$(printf '%s/%s-k%s/sample-%04d/result.json' "$out" "$name" "$kappa" "$k")
      if [ -f "$result" ]; then
        /usr/bin/env python3 - "$result" "$name" "$kappa" "$k" <<'EOF' || echo "| $name | $kappa | $k | **unreadable** $result | | | | | | |"
import json, sys
r = json.load(open(sys.argv[1]))
print(f"| {sys.argv[2]} | {sys.argv[3]} | {sys.argv[4]} | {'yes' if r['equilibrated'] else '**no**'} | {r['steps']} | "
      f"{r['tau']:.1f} | {r['phi_star']:.6f} | {r['z_star']:.3f} | {100 * r['rattler_fraction']:.2f} % | {r['wall_seconds']:.1f} |")
EOF
      else
        echo "| $name | $kappa | $k | **failed** (see $out/$name-k$kappa.log) | | | | | | |"
      fi
    done
  done
done
# The record: how many samples equilibrated, of how many.
total=$(find "$out" -path '*/sample-*/result.json' | wc -l)
equilibrated=$(grep -l '"equilibrated": true' $(find "$out" -path '*/sample-*/result.json') 2> /dev/null | wc -l)
/usr/bin/env python3 "$(dirname "$0")/record.py" convergence_matrix --command "bench/convergence_matrix.sh $*" \
  --note "samples of one size and 1:3 mixtures, Phi1 0.45-0.70, kappa 1e3-1e5, default DEM settings" \
  "samples=$total" "equilibrated=$equilibrated"
