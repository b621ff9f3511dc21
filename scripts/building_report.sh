#!/usr/bin/env bash
# The sweep of thesis Section 4.5 (base-isolated building, robust controller
# of Figure 4.3), reproduced with `tfsim building`, and docs/building.md
# written from the runs. Runs, in runs/building/:
#   taft         Taft (RSN15_KERN_TAF021), both coordinates, G = 5..30, CSV + figures
#   taft-mc      the same with --monte-carlo 20 (seed 1) over the +-20 % intervals,
#                run as 4 shards (taft-mc-shard-I, --shard I/4) and merged by
#                `tfsim merge`: the same report as the unsharded command
#   loma         Loma Prieta (LOMAP_GIL067), the thesis's second record
#   synthetic    the built-in synthetic record
#   pole-P       Taft with K(s) = (s + P)^4, P = 20 30 40 50 60 80 100
#   harmonic     Taft with d_i = 2G (so that d0 = (sum 1/d_i)^-1 = G)
#   nexp-3       Taft with the Bouc-Wen exponent n = 3
# Figures copied to docs/figures/building_*.png.
# Usage: scripts/building_report.sh [BUILD_DIR | PATH/TO/tfsim]   (default build)
# Environment (tests/docs_stale.sh): TFGEN_DOCS_DIR writes building.md and
# figures/ there instead of docs/, TFGEN_RUNS_DIR the runs instead of
# runs/building, TFGEN_GROUND_MOTIONS reads the PEER records from there
# instead of ../shared/data/ground-motions.
# The Monte Carlo's draws (every shard's items, by draw) are also written to
# $docs/data/building_taft_mc.json. TFGEN_BUILDING_MC_SHARD=I runs only shard
# I of the Monte Carlo, requires its draws to be exactly those of the
# checked-in docs/data/building_taft_mc.json (else exit 1: the file is stale)
# and takes the other shards' draws from that file: the page is then written
# from the same bytes at a quarter of the Monte Carlo's cost
# (tests/docs_stale.sh, docs/testing.md).
set -euo pipefail
cd "$(dirname "$0")/.."
tfsim=${1:-build}
[ -d "$tfsim" ] && tfsim=$tfsim/runtime/tfsim
[ -x "$tfsim" ] || { echo "building_report.sh: $tfsim is not executable" >&2; exit 1; }
out=${TFGEN_RUNS_DIR:-runs/building}
docs=${TFGEN_DOCS_DIR:-docs}
fig=$docs/figures
records=${TFGEN_GROUND_MOTIONS:-../shared/data/ground-motions}
taft=$records/RSN15_KERN_TAF021.AT2
loma=$records/LOMAP_GIL067.AT2
mc_shards=4                              # the Monte Carlo's shards
mc_data=docs/data/building_taft_mc.json  # the checked-in draws
mc_only=${TFGEN_BUILDING_MC_SHARD:-}
if [ -n "$mc_only" ] && ! { [ "$mc_only" -ge 1 ] && [ "$mc_only" -le "$mc_shards" ]; } 2>/dev/null; then
  echo "building_report.sh: TFGEN_BUILDING_MC_SHARD must be 1..$mc_shards, not '$mc_only'" >&2; exit 2
fi
mkdir -p "$out" "$fig"

# run NAME [tfsim building options...]; a failed case (exit 1) is kept and reported.
run() {
  local name=$1
  shift
  rm -rf "${out:?}/$name"
  "$tfsim" building --quiet --out "$out/$name" "$@" || [ $? -eq 1 ]
}
run taft --record "$taft"
mc_args=(--record "$taft" --monte-carlo 20 --seed 1 --no-csv --no-plots)
mc_dirs=()
for i in $(seq 1 "$mc_shards"); do
  mc_dirs+=("$out/taft-mc-shard-$i")
  if [ -z "$mc_only" ] || [ "$i" = "$mc_only" ]; then
    run "taft-mc-shard-$i" "${mc_args[@]}" --shard "$i/$mc_shards"
  fi
done
# The draws of the shard that ran SHARD.json against the checked-in ones;
# the other shards' files from it (the same sweep: identity, settings, argv)
# with their items from the checked-in draws.
if [ -n "$mc_only" ]; then
  ran=$out/taft-mc-shard-$mc_only/shard.json
  if ! cmp -s <(jq -c '.items' "$ran") \
              <(jq -c --argjson i "$mc_only" --argjson n "$mc_shards" '[.[] | select(.index % $n == $i - 1)]' "$mc_data"); then
    echo "building_report.sh: the draws of Monte Carlo shard $mc_only/$mc_shards differ from $mc_data:" \
         "the file is stale (rerun scripts/building_report.sh without TFGEN_BUILDING_MC_SHARD)" >&2
    exit 1
  fi
  for i in $(seq 1 "$mc_shards"); do
    [ "$i" = "$mc_only" ] && continue
    rm -rf "${out:?}/taft-mc-shard-$i"; mkdir -p "$out/taft-mc-shard-$i"
    jq --argjson i "$i" --argjson n "$mc_shards" --slurpfile d "$mc_data" \
      '.shard = $i | .items = [$d[0][] | select(.index % $n == $i - 1)]' "$ran" >"$out/taft-mc-shard-$i/shard.json"
  done
fi
rm -rf "${out:?}/taft-mc"
"$tfsim" merge --out "$out/taft-mc" "${mc_dirs[@]}" >/dev/null
mkdir -p "$docs/data"
# One draw a line: {"index": d, "result": [its cases]}, in the order of d.
{ echo "["; jq -s -c '[.[].items[]] | sort_by(.index) | .[]' "${mc_dirs[@]/%//shard.json}" | sed '$!s/$/,/'; echo "]"; } \
  >"$docs/data/building_taft_mc.json"
run loma --record "$loma"
run synthetic --no-csv
poles="20 30 40 50 60 80 100"
for p in $poles; do run "pole-$p" --record "$taft" --filter-pole "$p" --no-csv --no-plots; done
run harmonic --record "$taft" --d-rule harmonic --no-csv --no-plots
run nexp-3 --record "$taft" --n-exp 3 --no-csv --no-plots

for f in time_relative time_absolute mu_inf_relative mu_inf_absolute mu_rms_relative mu_rms_absolute control ground; do
  cp "$out/taft/$f.png" "$fig/building_$f.png"
done

# The "## TITLE..." section of a report.md, headings one level down.
section() {
  awk -v p="## $2" 'index($0, p) == 1 { on = 1; print "#" $0; next } on && /^## / { exit }
    on && /^#/ { print "#" $0; next } on { print }' "$1"
}
q() { jq -r "$2" "$out/$1/report.json"; }
# The thesis's qualitative findings in a report.json: "yes"/"no" per coordinate choice.
findings() {
  q "$1" '
    def ctl(c): [.cases[] | select(.coords == c and .gain != null and .ok)] | sort_by(.gain);
    def dec(v): [range(1; v | length) as $i | v[$i] < v[$i - 1]] | all;
    def inc(v): [range(1; v | length) as $i | v[$i] > v[$i - 1]] | all;
    (ctl("relative") | map(.peak)) as $r | (ctl("absolute") | map(.peak)) as $a |
    [ (dec($r | map(.base)) and inc($r | map(.drift)) and inc($r | map(.u_over_m1))),
      (dec($a | map(.base)) and dec($a | map(.drift)) and
       ([$a[].u_over_m1 / $a[0].u_over_m1 - 1 | fabs <= 0.2] | all)) ]
    | map(if . then "yes" else "no" end) | join(" ")'
}
# Peak entry KEY of coords C at gain G (null: uncontrolled) of run NAME.
peak() { q "$1" "[.cases[] | select(.coords == \"$2\" and .gain == $3)][0].peak.$4"; }
mu() { q "$1" "[.cases[] | select(.coords == \"$2\" and .gain == $3)][0].mu_inf.$4"; }
fx() { printf '%.2f' "$1"; }
sci() { printf '%.2e' "$1"; }

read -r taft_rel taft_abs <<<"$(findings taft)"
read -r loma_rel loma_abs <<<"$(findings loma)"
read -r syn_rel syn_abs <<<"$(findings synthetic)"
read -r harm_rel harm_abs <<<"$(findings harmonic)"
failed_mc=$(q taft-mc '[.monte_carlo.cases[].failures] | add')
retries_mc=$(q taft-mc '[.cases[].retries] | add')
# n = 3 against n = 1: the largest relative change of any table entry.
nexp_diff=$(jq -s '[ [.[0].cases, .[1].cases] | transpose[] | . as [$a, $b] |
  ("peak", "rms") as $w | ("base", "structure", "drift", "u_over_m1") as $k |
  select($a[$w][$k] > 0) | ($a[$w][$k] / $b[$w][$k] - 1 | fabs) ] | max' \
  "$out/taft/report.json" "$out/nexp-3/report.json")
# The perfect-regulation limit of u/m1 in absolute coordinates: x1 = x2 = 0 in
# (4.3) leaves u = -(k1 + alpha k0) d - c1 d' + (1 - alpha) D k0 z; its peak
# without the (tiny) z term, from the record's d and d' in any CSV.
u_limit=$(awk -F, 'NR > 1 { v = (1.185e7 + 0.5 * 61224.49) * $2 + 1.067e6 * $3; if (v < 0) v = -v; if (v > m) m = v }
  END { printf "%.3f", m / 6e5 }' "$out/taft/cases/absolute_uncontrolled.csv")
# How much less ground motion the thesis's record has, if its 0.99 is that limit.
less=$(awk -v a="$u_limit" 'BEGIN { printf "%.0f", 100 * (1 - 0.99 / a) }')
pgd=$(q taft '.record.pgd')
sweep_s=$(jq -r '.sweep_seconds' "$out/taft/timing.json")
threads=$(jq -r '.threads' "$out/taft/timing.json")
mt=$(q taft '.setup.M_theta')

pole_table() {
  echo "| K(s) | rel μ∞ y1, G = 5 → 30 [%] | rel ‖y2 − y1‖∞ [mm] | rel ‖u/m1‖∞ [m/s²] | abs μ∞ x1 [%] | abs ‖x2 − x1‖∞ [mm] | abs ‖u/m1‖∞ [m/s²] | retries | relative findings | absolute findings |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
  for p in $poles; do
    local n=pole-$p
    read -r fr fa <<<"$(findings "$n")"
    printf '| (s + %s)⁴ | %s → %s | %s → %s | %s → %s | %s → %s | %s → %s | %s → %s | %s | %s | %s |\n' "$p" \
      "$(fx "$(mu $n relative 5 base)")" "$(fx "$(mu $n relative 30 base)")" \
      "$(fx "$(awk -v v="$(peak $n relative 5 drift)" 'BEGIN { print 1000 * v }')")" \
      "$(fx "$(awk -v v="$(peak $n relative 30 drift)" 'BEGIN { print 1000 * v }')")" \
      "$(fx "$(peak $n relative 5 u_over_m1)")" "$(fx "$(peak $n relative 30 u_over_m1)")" \
      "$(fx "$(mu $n absolute 5 base)")" "$(fx "$(mu $n absolute 30 base)")" \
      "$(fx "$(awk -v v="$(peak $n absolute 5 drift)" 'BEGIN { print 1000 * v }')")" \
      "$(fx "$(awk -v v="$(peak $n absolute 30 drift)" 'BEGIN { print 1000 * v }')")" \
      "$(fx "$(peak $n absolute 5 u_over_m1)")" "$(fx "$(peak $n absolute 30 u_over_m1)")" \
      "$(q $n '[.cases[].retries] | add')" "$fr" "$fa"
  done
  printf '| thesis (unknown K) | 52.67 → 14.97 | 0.34 → 0.78 | 0.78 → 1.85 | 11.97 → 2.21 | 0.094 → 0.037 | 0.99 → 0.99 | | yes | yes |\n'
}

{
  cat <<EOF
# The base-isolated building: the sweep of thesis Section 4.5

Generated by \`scripts/building_report.sh\` from runs of \`tfsim building\`
(the same program is also installed as \`tfbuild\`), the closed loop of thesis Chapter 4: the two-mass
base-isolated structure of (4.1)–(4.6) with the Bouc–Wen isolator
(Tables 4.1–4.2, \`runtime/building/building.hpp\`), the robust tuning-functions
controller of Figure 4.3 (n = 4, m = 2, ρ = 2; spec section 4) applying the
force u at the base, the regulation objective y_r ≡ 0 of the measured y1
(relative coordinates) or x1 (absolute coordinates). The issue's command:

    tfsim building --record ../shared/data/ground-motions/RSN15_KERN_TAF021.AT2 \\
                   --coords absolute --gains 5,10,15,20,25,30 --out runs/taft-abs

writes DIR/report.md, DIR/report.json, DIR/cases/<coords>_<G|uncontrolled>.csv and
the figures. Without \`--record\` it runs the built-in synthetic record.

## What is computed

- **The loop** (\`runtime/building_loop.{hpp,cpp}\`). The state
  [building (5), η (4), λ (4), θ̂ (7), ρ̂ (1)] is integrated by fixed-step
  classical RK4; the controller is evaluated at every stage with the
  stage's y (y1 or x1), η, λ, θ̂, ρ̂ and y_r = ẏ_r = ÿ_r = 0, and its u drives
  the building, its η̇, λ̇, θ̂̇, ρ̂̇ the rest. The ground motion enters the
  building model only (d̈ in (4.1)–(4.2), d and ḋ in (4.3)–(4.4), as the
  piecewise-polynomial d(t) of \`ground_motion.hpp\`); the controller never
  sees it. Everything starts at rest; no allocation in the time loop.
- **The controller** is \`tfgen --n 4 --rho 2 --design robust\`, generated by
  runtime/CMakeLists.txt at build time as \`tf_building_robust.hpp\` and linked
  into \`runtime/building/linked_controller.cpp\` (\`TFGEN_LINKED_CONTROLLER\`); \`--header H\`
  instead loads another generated robust n = 4, m = 2 header at run time
  (\`load_controller\`, compiled and cached like tfsim's).
- **The sweep** (\`runtime/building_sweep.{hpp,cpp}\`): for each coordinate
  choice the uncontrolled structure (u ≡ 0) and one run per gain
  G = c0 = d0 = g0, γ = 30, Γ = 30 I, σ_sθ = σ_sρ = 40; the cases run in
  parallel (longest first), the result does not depend on the thread count.
- **Norms** as the thesis defines them: ‖w‖∞ = max_t |w(t)| over every RK4
  step, ‖w‖RMS = (1/T ∫₀ᵀ w² dt)^½ by the trapezoid rule over the record's
  duration T. "base", "structure", "drift" are y1, y2, y2 − y1 (relative) or
  x1, x2, x2 − x1 (absolute), as in Tables 4.4–4.7; u/m1 uses the true m1.
- **The indices** (4.18)–(4.19): μ = 100 · ‖controlled‖ / ‖uncontrolled‖, per
  signal, against the uncontrolled run in the same coordinates.
- **Monte Carlo** (\`--monte-carlo N --seed S\`, Section 4.4.2): every one of
  m1, m2, k̄1, k̄2, c̄1, c̄2, k0, α uniform in nominal · [1 − R, 1 + R]
  (\`--spread R\`, default 0.2; α clipped to [0, 1]), or in an interval given
  by name (\`--interval k1=1.0e7:1.4e7,alpha=0.3:0.7\`, SI units; the
  thesis gives no numbers, so the default is the ±20 % box), drawn from one
  mt19937_64(S) stream (\`BuildingIntervals\`); the whole sweep per draw with
  the nominal design (θ̂(0), ρ̂(0)) and the box's M_θ = max ‖θ‖, M_ρ = max 1/b2;
  every table entry and μ reported as mean ± sd [min, max].
- **report.json**: \`"cases"\`, one object per run with \`"coords"\`
  ("relative" or "absolute"), \`"gain"\` (null when uncontrolled, else
  c0 = d0 = g0), \`"peak"\` and \`"rms"\`, each with \`"base"\`,
  \`"structure"\`, \`"drift"\` (in the run's coordinates, metres) and
  \`"u_over_m1"\` (m/s², 0 when uncontrolled); also the velocities, both
  coordinates' y1, y2, x1, x2, \`"mu_inf"\`/\`"mu_rms"\`, the substeps, steps,
  retries, ‖θ̂‖ and ρ̂ ranges, the CSV name; \`"record"\`, \`"setup"\`
  and \`"monte_carlo"\` (per case: failures and the spreads). Nothing that
  depends on the clock: the wall times and the thread count are in
  **timing.json**, so the same command gives the same bytes.
- **cases/*.csv** (at the record's samples): t, d, d_dot, d_ddot, y1, y2, x1,
  x2, vy1, vy2, vx1, vx2, drift, z_bw (Bouc–Wen z), Phi (N), u_over_m1, z1, z2
  (the controller's error variables), theta_hat[1..7], rho_hat.
- **Figures** (gnuplot, \`figures.gp\` beside them): ground.png (Figure 4.4),
  time_relative.png / time_absolute.png (Figures 4.5 / 4.6, the largest gain
  against the uncontrolled run), mu_inf_*.png (4.7, 4.8), mu_rms_*.png (4.9,
  4.10), control.png (4.11).

## The setup: what the thesis does not say

1. **The controller's unit of force.** In SI newtons b2 = 1/m1 = 1.67e-6 and
   ρ = 1/b2 = 6e5, and the design is not scale-invariant: d_i, g0 and Γ
   multiply terms of different units. The nonlinear damping of α2,
   d2 (∂α1/∂y)² with ∂α1/∂y ≈ ρ̂ (θ̂_{a3} − c1 − d1), puts the z2 mode at
   about 1e14 1/s: explicit RK4 needs h ≈ 1e-14 s; at h = dt/8 or dt/1000
   the SI loop (\`--u-unit 1\`) diverges within the first 3 ms. We let the
   controller compute the control *acceleration*: u [N] = m̂1 · u_ctl with
   the nominal m̂1 = 6e5 kg (\`--u-unit\`, default m̂1), so that b2 = m̂1/m1 (1 at the nominal plant),
   ρ̂ ≈ 1, θ̂ = [1, c̄2/m2, k̄2/m2, a3, a2, a1, a0] and the z2 mode sits at
   c2 + d2 (ρ̂ (â3 − c1 − d1))² ≈ 7.6e4 1/s at G = 30. The thesis tabulates
   u/m1, "the control signal acceleration", which is that u_ctl.
2. **Filter gains** K(s) = (s + 60)⁴, k = (240, 21600, 864000, 1.296e7)
   (\`--filter-pole\`, \`--k\`): the pole just above the structure's highest
   natural frequency, √((k̄1 + α k0 + k̄2)/m1 + k̄2/m2) ≈ 55 rad/s (the
   fixed-base structure: √(k̄2/m2) = 38.7 rad/s). The thesis does not give
   its k; they are the dominant knob (see the filter table below).
3. **c0 = d0 = g0 = G** sets c1 = c2 = d1 = d2 = g0 = G (\`--d-rule equal\`,
   the Chapter 5 convention c_i = d_i = κ). Section 4.4.4 defines
   c0 = min c_i and d0 = (Σ 1/d_i)⁻¹; \`--d-rule harmonic\` (d_i = 2G) honours
   that reading, at 5× the RK4 steps (the z2 mode grows like d2 (3G)²).
4. **Initial estimates**, as a designer would: θ̂(0) = θ of (4.13) at the
   nominal Tables 4.1–4.2 and ρ̂(0) = 1/b̂2(0) = 1 (the choice the thesis
   recommends after (2.114)). M_θ = ‖θ(nominal)‖ = $(printf '%.6g' "$mt")
   (Section 4.4.2's formula); M_ρ = 1.2, the largest 1/b2 over the ±20 % box
   (the thesis gives no M_ρ). σ switches with the generated C¹ cubic.
   With Γ = 30 I on parameters of size 1–3e4, θ̂ hardly moves: ‖θ̂‖ stays at
   M_θ and ρ̂ within 0.1 % of 1 (report.md's "Runs" table).
5. **Integration step**: h = dt/m with m = max(8, ⌈dt · λ_fast / 2⌉), λ_fast
   the larger of the z2 mode above, k1 and the structure's frequency
   (\`building_stiffness\`): m = 8, 8, 8, 32, 93, 205, 383 for G = 0, 5, ..., 30
   at dt = 0.01 s. \`tests/building_loop_test.cpp\` checks that 4× as many
   substeps change the RMS entries by < 1e-5 and the peaks by < 5e-4
   (the peak of a 55 rad/s oscillation between two steps). The stiffness
   grows with the signals; a run that fails is rerun with 4× the substeps,
   at most twice (reported as "retries").
6. **The record**: PEER NGA-West2 RSN15, Kern County 1952, Taft Lincoln
   School, component N21E (the shared \`RSN15_KERN_TAF021.AT2\`), 5435
   samples at 0.01 s, in g × 9.81, baseline-corrected by a linear function
   of t in the acceleration so that the final velocity and displacement
   vanish (\`ground_motion.hpp\`). PGA 0.159 g, PGD $(printf '%.4f' "$pgd") m.

## Taft: our tables beside the thesis's Tables 4.4–4.8

From \`runs/building/taft/report.md\` (the thesis's columns are its tables;
its Table 4.7 has two blank entries).

EOF
  section "$out/taft/report.md" "Tables"
  section "$out/taft/report.md" "Indices"
  cat <<EOF
The thesis's qualitative findings (Section 4.5.2), as \`tests/building_loop_test.cpp\`
checks them on these runs:

| finding | Taft | Loma Prieta | synthetic | Taft, d_i = 2G |
|---|---|---|---|---|
| relative: ‖y1‖∞ decreases, the drift and ‖u/m1‖∞ grow with the gains | $taft_rel | $loma_rel | $syn_rel | $harm_rel |
| absolute: ‖x1‖∞ and the drift decrease, ‖u/m1‖∞ within ±20 % of its value at G = 5 | $taft_abs | $loma_abs | $syn_abs | $harm_abs |

Also as in the thesis: at every gain the absolute-coordinate control is
smaller and its drift far below the relative one's; μ is lower for the base
than for the structure; in absolute coordinates x1 and x2 move as one.

### Figures (Taft)

Copies of \`runs/building/taft/*.png\` (docs/figures/building_*.png).

![Figure 4.4](figures/building_ground.png)

![Figure 4.5](figures/building_time_relative.png)

![Figure 4.6](figures/building_time_absolute.png)

![Figure 4.7](figures/building_mu_inf_relative.png)

![Figure 4.8](figures/building_mu_inf_absolute.png)

![Figure 4.9](figures/building_mu_rms_relative.png)

![Figure 4.10](figures/building_mu_rms_absolute.png)

![Figure 4.11](figures/building_control.png)

## Where we differ from the thesis, and why

**The record.** Uncontrolled, our Taft response is larger than the thesis's:
‖y1‖∞ $(sci "$(peak taft relative null base)") m against 1.9845e-2 (2.7×), ‖x1‖∞
$(sci "$(peak taft absolute null base)") against 5.9997e-2 (1.33×), the drift
$(sci "$(peak taft relative null drift)") against 1.449e-4 (2.8×), while
‖x1‖RMS agrees ($(sci "$(q taft '[.cases[] | select(.coords == "absolute" and .gain == null)][0].rms.base')")
against 2.5625e-2). Without control the structure is practically linear
(next paragraph): an isolation mode at 3.1 rad/s (T ≈ 2 s, ζ ≈ 14 %) carrying
both masses, so ‖y1‖∞ is the record's spectral displacement near 2 s and x1
follows the ground displacement. The thesis does not say which Taft
component or processing it used (N21E or S69E, the filtering and baseline
correction of its file, possibly a different digitisation); judging by the
absolute-coordinate control effort below, its record has about $less % less
ground displacement and velocity than ours, and less energy near 2 s. Ratios (μ) take
out most of the amplitude difference, not all of it (the loop is not
linear in the disturbance: Υ1 and the nonlinear damping are not).

**The Bouc–Wen exponent n** (not in Table 4.2) does not matter: with
k0 = 61224.49 N/m the hysteretic force (1 − α) D k0 z is at most 750 N,
against k̄1 y1 ≈ 6e5 N; n = 3 changes no table entry by more than
$(printf '%.1e' "$nexp_diff") (relative) against n = 1 (\`--n-exp\`).

**The absolute-coordinate control effort** is set by the record, not by the
controller: regulating x1 = x2 = 0 in (4.3) needs
u = −(k̄1 + α k0) d − c̄1 ḋ + (1 − α) D k0 z, whose peak over our record is
$u_limit m/s² per m1; our ‖u/m1‖∞ goes $(fx "$(peak taft absolute 5 u_over_m1)") → $(fx "$(peak taft absolute 30 u_over_m1)") from G = 5 to 30, the thesis's
0.99 throughout, the limit of a record with about
$less % less ground displacement and velocity than ours (PGD
$(printf '%.1f' "$(awk -v v="$pgd" 'BEGIN { print 100 * v }')") cm). This is why the control stays constant as the gains grow.
In relative coordinates the limit is u/m1 = d̈ + ẍ2 of the structure on a
held base (and the drift that structure's drift), which the loop approaches
from below as its gain grows: the drift and the control grow.

**Filter gains** decide how strong the loop is, more than c0 = d0 = g0 do.
The K-filters reconstruct ẏ from y; for the disturbance p (y = B/A u + p)
the z1 equation is forced by ε2 + ṗ + a3 p, which the filter cancels below
its bandwidth. Slow filters leave the structural mode (38.7–55 rad/s) to
the controller's guesswork: the loop resonates with it, and the drift and
the control *fall* with the gain (relative coordinates) or the control
starts far above the absolute limit. Taft, G = 5 → 30 (retries: runs that
needed more substeps):

EOF
  pole_table
  cat <<EOF

The thesis's relative-coordinate μ∞ (53 % → 15 %) is that of a slower loop
than ours, about K = (s + 30)⁴; but there our drift and control fall with the
gain, while the thesis's grow, as ours do only with the pole above the
structure's frequencies. No single pole reproduces both. We keep (s + 60)⁴,
the smallest round pole above the structure's frequencies for which every
finding holds, and report the rest rather than tune K to the tables. With d_i = 2G
(\`runs/building/harmonic\`) the loop is stronger at the same G
(relative μ∞ y1 $(fx "$(mu harmonic relative 5 base)") → $(fx "$(mu harmonic relative 30 base)") %); the findings hold: $harm_rel / $harm_abs.

## Monte Carlo over the intervals (Section 4.4.2)

\`runs/building/taft-mc\`: 20 structures from the ±20 % box, seed 1, the
whole Taft sweep for each; $failed_mc failed runs, $retries_mc retries in the
nominal sweep.

EOF
  section "$out/taft-mc/report.md" "Monte Carlo" | sed -n '/^#### relative coordinates, peak norms/,$p'
  cat <<EOF

## Speed

The full sweep (2 coordinates × 7 cases × the 54.34 s Taft record,
8.0 million RK4 steps, 32 million controller evaluations) took
$(printf '%.2f' "$sweep_s") s on $threads threads when this page was generated (on a
machine shared with other jobs); \`bench/building.sh\` times the whole
command (record, integration, CSV, report, figures). The
controller's eval (≈ 125 ns, 464 operations, four per step) is most of a step;
the G = 30 runs are half of the steps (their z2 mode at 7.6e4 1/s).

## Options

\`tfsim building --help\` lists them: \`--record\`, \`--synthetic-seed\`,
\`--coords relative|absolute|both\` (with one choice, the report says which
tables and figures \`--coords both\` adds), \`--gains\`, \`--out\`, \`--monte-carlo N\`,
\`--seed\`, \`--spread\`, \`--interval P=LO:HI,...\`, \`--n-exp\`, \`--filter-pole\` or \`--k\`,
\`--d-rule equal|harmonic\`, \`--gamma\`, \`--Gamma\`, \`--sigma-s\`, \`--u-unit\`,
\`--m-theta\`, \`--m-rho\`, \`--substeps\`, \`--h-lambda\`, \`--threads\`,
\`--header\` (with \`--cache\`, \`--cxx\`), \`--no-plots\`, \`--no-csv\`,
\`--quiet\`, \`--shard I/N\` (the draws d with d mod N = I − 1 into \`OUT/shard.json\`,
merged by \`tfsim merge\`: [scale-out.md](scale-out.md)). An option that has no effect in the given combination is an
error naming the option it needs: \`--seed\`, \`--spread\`, \`--interval\` and \`--shard\`
need \`--monte-carlo\`, \`--cache\` and \`--cxx\` need \`--header\`,
\`--synthetic-seed\` needs the synthetic record (no \`--record\`) and
\`--h-lambda\` the automatic substeps (no \`--substeps M\` > 0);
contradictory options (\`--k\` and \`--filter-pole\`, \`--spread\` and an
\`--interval\` for all 8 parameters) are an error naming both. Every check
runs before the sweep starts and before anything is written to DIR (a
\`--header\` must be the robust n = 4, m = 2 design, read from its manifest
before the header is compiled). Exit
status 0, 1 when a run diverged (its report is still written) or a tool
failed, 2 on bad input. On a terminal a progress line on stderr counts the cases
done (after 2 s; none with \`--quiet\` or when stderr is not a terminal).
EOF
} >"$docs/building.md"
echo "wrote $docs/building.md and $fig/building_*.png from $out/"
