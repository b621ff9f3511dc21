#!/usr/bin/env bash
# The sensitivity report of thesis Chapter 5 (Section 5.3, Tables 5.1/5.2,
# Figures 5.2/5.3), reproduced with `tfsim --report sensitivity` on the
# Chapter 5 loop (n = rho = 3, a0 = 0 known, a2 = b0 = 1), eps = 1e-7,
# t in [0, 4]. Runs, in runs/sensitivity/:
#   thesis_stable, thesis_unstable  a1 = 5 / -1, the thesis's filter gains
#                                   k = 12.26,62.5,135 (fitted to (5.21)), kappa = 0.5, 2
#   stable, unstable                the issue's command: a1 = 5 / -1, default k = 12,48,64
#   k331                            a1 = 5, k = 3,3,1
#   sweep                           a1 = 5, thesis k, kappa = 0.25 .. 3 (fp error against kappa)
# and writes docs/sensitivity.md from their report.md/report.json, with the
# figures copied to docs/figures/sensitivity_*.png.
# Usage: scripts/sensitivity_report.sh [BUILD_DIR | PATH/TO/tfsim]   (default build)
# Environment (tests/docs_stale.sh): TFGEN_DOCS_DIR writes sensitivity.md and
# figures/ there instead of docs/, TFGEN_RUNS_DIR the runs instead of
# runs/sensitivity.
set -euo pipefail
cd "$(dirname "$0")/.."
tfsim=${1:-build}
[ -d "$tfsim" ] && tfsim=$tfsim/runtime/tfsim
[ -x "$tfsim" ] || { echo "sensitivity_report.sh: $tfsim is not executable" >&2; exit 1; }
out=${TFGEN_RUNS_DIR:-runs/sensitivity}
docs=${TFGEN_DOCS_DIR:-docs}
fig=$docs/figures
mkdir -p "$out" "$fig"
thesis_k=12.26,62.5,135

report() {  # NAME a1 KAPPAS [extra tfsim options...]
  local name=$1 a1=$2 kappas=$3
  shift 3
  rm -rf "${out:?}/$name"
  "$tfsim" --n 3 --rho 3 --known a0=0 --plant "b0=1,a2=1,a1=$a1" --gains "kappa=$kappas" --t-end 4 \
    --report sensitivity --eps 1e-7 --quiet --out "$out/$name" "$@"
}
report thesis_stable 5 0.5,2 --k $thesis_k
report thesis_unstable -1 0.5,2 --k $thesis_k
report stable 5 0.5,2
report unstable -1 0.5,2
report k331 5 0.5,2 --k 3,3,1
report sweep 5 0.25,0.5,1,1.5,2,2.5,3 --k $thesis_k

# The "## TITLE..." section of a report.md, headings one level down.
section() {
  awk -v p="## $2" 'index($0, p) == 1 { on = 1; print "#" $0; next } on && /^## / { exit } on { print }' "$1"
}
# The table of max_t Dx of a report, without its heading.
maxima() { section "$out/$1/report.md" "max_t Dx" | tail -n +3; }
# jq on a report.json
q() { jq -r "$2" "$out/$1/report.json"; }
sci() { printf '%.3e' "$1"; }
# The three largest max_t Dx of run I of a report.
top3() { q "$1" ".runs[$2].max_D | to_entries | sort_by(-.value) | .[0:3] | map(.key) | join(\", \")"; }
# Over the rows of a report's Table 5.1/5.2 layout (x | κ = 0.5 | κ = 2 |
# thesis 0.5 | thesis 2): "lo to hi" of ours / thesis's for κ column C (1, 2).
range() {
  maxima "$1" | awk -F'|' -v c="$2" '
    $2 ~ /^ (eta|lambda|theta_hat|rho_hat|y)/ { a = $(c + 2); b = $(c + 4); gsub(/[* ]/, "", a); gsub(/[* ]/, "", b);
      r = a / b; if (lo == "" || r < lo) lo = r; if (hi == "" || r > hi) hi = r }
    END { printf "%.2f to %.2f", lo, hi }'
}
# "W N1 N": the largest |ours / thesis's − 1| in %, how many entries are within 1 %, of how many.
worst_pct() {
  maxima "$1" | awk -F'|' '
    $2 ~ /^ (eta|lambda|theta_hat|rho_hat|y)/ {
      for (c = 1; c <= 2; ++c) { a = $(c + 2); b = $(c + 4); gsub(/[* ]/, "", a); gsub(/[* ]/, "", b);
        d = a / b - 1; if (d < 0) d = -d; if (d > w) w = d; n1 += d < 0.01; n++ } }
    END { printf "%.1f %d %d", 100 * w, n1, n }'
}

for k in 0.5 2; do
  cp "$out/thesis_stable/kappa_$k/sensitivity.png" "$fig/sensitivity_stable_kappa_${k}_D.png"
  cp "$out/thesis_stable/kappa_$k/nu.png" "$fig/sensitivity_stable_kappa_${k}_nu.png"
done
cp "$out/thesis_unstable/kappa_2/sensitivity.png" "$fig/sensitivity_unstable_kappa_2_D.png"
cp "$out/thesis_stable/kappa_2/fp_error.png" "$fig/sensitivity_stable_kappa_2_fp_error.png"
cp "$out/sweep/max_D_kappa.png" "$fig/sensitivity_sweep_max_D.png"
cp "$out/sweep/fp_error_kappa.png" "$fig/sensitivity_sweep_fp_error.png"
cp "$out/sweep/poles_kappa.png" "$fig/sensitivity_sweep_poles.png"
# The log-log slope of a run quantity (jq path on a run) from the first to the last κ of the sweep.
slope() {
  q sweep "(.runs[0] | $1) as \$a | (.runs[-1] | $1) as \$b | ((\$b / \$a | log) / ((.runs[-1].kappa / .runs[0].kappa) | log) * 10 | round / 10)"
}

t05=$(q thesis_stable '.runs[0].max_D["eta[1]"]')
t2=$(q thesis_stable '.runs[1].max_D["eta[1]"]')
share05=$(q thesis_stable '.runs[0].model_check.leading_share')
share2=$(q thesis_stable '.runs[1].model_check.leading_share')
check=$(jq -s '[.[].runs[].model_check.relative] | max' "$out"/*/report.json)
k331_05=$(q k331 '.runs[0].max_D["eta[1]"]')
k331_2=$(q k331 '.runs[1].max_D["eta[1]"]')
meas2=$(q thesis_stable '.runs[1].fp_error.measured')
meas3=$(q sweep '.runs[-1].fp_error.measured')
ratio_lo=$(q sweep '[.runs[] | .fp_error.predicted / .fp_error.measured] | min')
ratio_hi=$(q sweep '[.runs[] | .fp_error.predicted / .fp_error.measured] | max')
ratio_all=$(jq -s -r '[.[].runs[] | .fp_error.predicted / .fp_error.measured] | "\(min) \(max) \(length)"' "$out"/*/report.json)
read -r ratio_all_lo ratio_all_hi ratio_all_n <<<"$ratio_all"
margin=$(q sweep '1e-6 / ([.runs[] | .fp_error.measured] | max)')
crit_below=$(q sweep '[.runs[] | select(.fp_error.criterion < .fp_error.measured) | .kappa | tostring] | join(", ")')
grow=$(awk -v a="$t05" -v b="$t2" 'BEGIN { printf "%.0f", b / a }')
grows_all=$(jq -r '[.runs[0].max_D as $a | .runs[1].max_D | to_entries[] | .value > $a[.key]] | all' \
  "$out"/{thesis_stable,thesis_unstable,stable,unstable,k331}/report.json | sort -u)
if [ "$grows_all" = true ]; then grows="Every entry of every table grows from κ = 0.5 to κ = 2."
else grows="Not every entry grows from κ = 0.5 to κ = 2."; fi
read -r w51 n51 all51 <<<"$(worst_pct thesis_stable)"
read -r w52 n52 all52 <<<"$(worst_pct thesis_unstable)"
unsafe331() { q k331 ".runs[$1].unsafe_inputs | length"; }
n_in=$(q k331 '.inputs | length')
d_lo=$(q sweep '[.runs[] | select(.kappa <= 1) | .max_D["eta[1]"]] | min * 100')
d_hi=$(q sweep '[.runs[] | select(.kappa <= 1) | .max_D["eta[1]"]] | max * 100')
d_15=$(q sweep '[.runs[] | select(.kappa >= 1.5) | .max_D["eta[1]"]] | min')
d_3=$(q sweep '[.runs[] | select(.kappa >= 1.5) | .max_D["eta[1]"]] | max')
clean=$(q sweep '[.runs[] | select(.unsafe_inputs | length == 0) | .kappa | tostring] | join(", ")')
marginal_sweep=$(q sweep '[.runs[] | select(.verdict == "marginal") | .kappa | tostring] | join(", ")')
unsafe_sweep=$(q sweep '[.runs[] | select(.verdict == "not safe") | .kappa | tostring] | join(", ")')
fp_max=$(q sweep '[.runs[] | .fp_error.measured, .fp_error.predicted] | max')
fp_safe=$(q sweep '[.runs[] | .rounding_safe] | all')
safe_sweep=$(q sweep '[.runs[] | select(.safe) | .kappa | tostring] | join(", ")')
safe331=$(q k331 '[.runs[] | select(.safe) | .kappa | tostring] | join(", ")')

{
  cat <<EOF
# Numerical sensitivity of the control law (thesis Chapter 5)

Generated by \`scripts/sensitivity_report.sh\` from six runs of
\`tfsim --report sensitivity\` (docs/runtime.md) on Chapter 5's loop: n = ρ = 3,
a0 = 0 known, a2 = b0 = 1, a1 = 5 (stable) or a1 = −1 (unstable), unit step
reference through 1/(p1 p2), ε = 1e-7, t ∈ [0, 4], adaptive Dormand–Prince.
The thesis does not state its filter gains; fitting our ν_{1,12} to its
(5.21) gives k ≈ (12.26, 62.5, 135) (\`tests/sensitivity_test.cpp\`), and with
those gains the tables below reproduce its Tables 5.1 and 5.2. The issue's
command uses tfsim's default K(s) = (s + 4)³, k = (12, 48, 64):

    tfsim --n 3 --rho 3 --known a0=0 --plant b0=1,a2=1,a1=5 --gains kappa=0.5,2 \\
          --t-end 4 --report sensitivity --eps 1e-7 --out DIR

Both of the thesis's plants in one report (runs in DIR/plant_1, DIR/plant_2,
tables, verdicts and figures per plant): give \`--plant\` twice, e.g.
\`--plant b0=1,a2=1,a1=5 --plant b0=1,a2=1,a1=-1 --k 12.26,62.5,135\`.

## What is computed

- **Dx(t)** (Section 5.3.1, Table 5.1). At every sample (0.01 s) of the
  unperturbed run, the compiled law is evaluated again with one input x
  shifted by ε, at the same state: ũ_x = f(..., x + ε, ...), and
  Dx(t) = |u(t) − ũ_x(t)| / max_t |u(t)|. The run itself is never
  perturbed (that is \`--perturb\`, Figure 5.1). Inputs: y, η, λ, θ̂, ρ̂
  (the reference y_r^{(j)} is exact). Code: \`runtime/sensitivity.{hpp,cpp}\`.
- **Degrees and ν_{1,J}** (5.20), (5.21): from \`codegen/tf/sensitivity.hpp\`
  (degrees from the DAG evaluated as bivariate polynomials in (ε, κ);
  ν_{1,J} = −[κ^J] ∂u/∂x in closed form; \`tfgen --sensitivity X --format json\`
  prints them, docs/generator.md#sensitivity), and the generated code of all
  ν_ij, compiled like a controller and evaluated along the run (Figure 5.3).
  (5.20) with those ν_ij reproduces the measured u − ũ_η1 to
  $(sci "$check") relative in every run below: the symbolic and the numerical
  side agree.
- **The real rounding error** (beyond the thesis). At every sample u is
  also evaluated from the design DAG in CLN at 60 digits, from the same
  double inputs, converted exactly; err(t) = |u_double − u_CLN| / max|u|.
  The ε-model's prediction for rounding, every input off by 2^-53 |x|:
  pred(t) = Σ_x Dx(t) |x(t)| 2^-53 / ε.
- **report.json**: \`"runs"\`, one object per κ with \`"kappa"\`, \`"plant"\`
  (the coefficients, e.g. {"b0": 1, "a2": 1, "a1": 5}), \`"k"\`, \`"eps"\`,
  \`"max_abs_u"\`, \`"max_D"\` (slot name → max_t Dx), and \`t_max_D\`,
  \`max_abs_x\`, \`unsafe_inputs\` (max Dx > 0.1), \`marginal_inputs\`
  (0.01 < max Dx ≤ 0.1), \`nu_1_J\`, \`model_check\`, \`fp_error\`
  (\`measured\`, \`predicted\`, \`criterion\`), \`rounding_criterion\`,
  \`rounding_safe\`, \`not_safe_because\`, the \`verdict\` ("safe",
  "marginal" or "not safe"; "did not finish", with every judgment null,
  for a run that diverged) and \`safe\` (no unsafe input, rounding safe;
  a marginal κ is safe); at the top the setting,
  the criteria and \`"sensitivity"\` (degrees, ν_{1,J}). Per run:
  \`sensitivity.csv\` (t, u, D[<slot>]..., nu_1_J, D_model), \`fp_error.csv\`
  (t, u, u_exact, err, pred) and the figures.

EOF
  section "$out/thesis_stable/report.md" "Degrees"
  section "$out/thesis_stable/report.md" "ν_"
  cat <<EOF
With k = (12.26, 62.5, 135) every coefficient of (5.21) is reproduced to the
three digits printed (−8.08e7 against −8.07e7 for (y − y_r)η₂) except the
sign of the (y − y_r)η₁ term: +8.24e8 here, −8.24e8 in (5.21). We take it
for a misprint in the thesis (the other eight fit). The coefficients depend
on k: with (s + 4)³ the constant is 9.83e5, with (s + 1)³ it is 3.84e3
(the ν_{1,12} section of each run's report.md: \`scripts/sensitivity_report.sh\`
writes the runs to runs/sensitivity/, which is not checked in; or one run,
e.g. \`tfsim ... --k 3,3,1 --report sensitivity --out DIR\`, then DIR/report.md).

## Table 5.1: the stable plant (a1 = 5), the thesis's k

EOF
  maxima thesis_stable
  echo "## Table 5.2: the unstable plant (a1 = −1), the thesis's k"
  echo
  maxima thesis_unstable
  cat <<EOF
With the thesis's gains our tables agree with the thesis's: $n51 of the $all51
entries of Table 5.1 and $n52 of the $all52 of Table 5.2 within 1 %, the largest
difference $w51 % and $w52 % (Dη₁ at κ = 0.5, above the thesis's), although
its k is only known to about three digits and its integrator is not stated.
η₁ is the most sensitive input; the three largest maxima are
$(top3 thesis_stable 0) and $(top3 thesis_stable 1) (stable, κ = 0.5 and 2),
$(top3 thesis_unstable 0) and $(top3 thesis_unstable 1) (unstable). $grows
max Dη₁ grows ${grow}x from κ = 0.5 to κ = 2 on the stable plant (thesis: 700x).

The thesis's argument (Section 5.3.3) is that the term ν_{1,12} ε κ^12
dominates. It does at κ = 2: where |u − ũ_η1| peaks, that term alone is
$(printf '%.2f' "$share2") of it. At κ = 0.5 it is $(sci "$share05") of it: the low powers of κ
dominate there, which is why max Dη₁ grows by far less than (2/0.5)^12 = 1.7e7.

### Other filter gains

The issue's command, K(s) = (s + 4)³, stable plant:

EOF
  maxima stable
  echo "Unstable plant, K(s) = (s + 4)³:"
  echo
  maxima unstable
  echo "K(s) = (s + 1)³, k = (3, 3, 1), stable plant:"
  echo
  maxima k331
  cat <<EOF
With (s + 4)³, ours divided by the thesis's is $(range stable 1) at κ = 0.5 and
$(range stable 2) at κ = 2 (stable), $(range unstable 1) and $(range unstable 2) (unstable): the same
orders of magnitude and the same ordering. With (s + 1)³ the ordering still
holds (η₁ largest; the test asks it for both gain sets and both plants),
but the sizes do not: max Dη₁ is $(sci "$k331_05") at κ = 0.5 and $(sci "$k331_2") at κ = 2
(thesis's k: $(sci "$t05") and $(sci "$t2")); $(unsafe331 0) of the $n_in inputs are unsafe at
κ = 0.5 and $(unsafe331 1) at κ = 2. The filter gains matter as much as κ, and the
thesis's tables hold for its k.

## Figures 5.2 and 5.3 (the thesis's k)

Dx(t), stable plant, κ = 2 (the thesis's Figure 5.2) and κ = 0.5:

![Dx(t), a1 = 5, kappa = 2](figures/sensitivity_stable_kappa_2_D.png)

![Dx(t), a1 = 5, kappa = 0.5](figures/sensitivity_stable_kappa_0.5_D.png)

Unstable plant, κ = 2:

![Dx(t), a1 = -1, kappa = 2](figures/sensitivity_unstable_kappa_2_D.png)

ν_{1,12}(t) of η₁ (Figure 5.3; the thesis reads "ν_{1,12} ≈ 10⁶"), κ = 2 and κ = 0.5:

![nu_{1,12}(t), kappa = 2](figures/sensitivity_stable_kappa_2_nu.png)

![nu_{1,12}(t), kappa = 0.5](figures/sensitivity_stable_kappa_0.5_nu.png)

max_t Dx against κ (κ = 0.25, 0.5, 1, 1.5, 2, 2.5, 3, stable plant):

![max Dx against kappa](figures/sensitivity_sweep_max_D.png)

EOF
  echo "## The rounding error of the double-precision eval, against κ (the thesis's k)"
  echo
  section "$out/sweep/report.md" "Rounding" | tail -n +2
  cat <<EOF
![rounding error against kappa](figures/sensitivity_sweep_fp_error.png)

Along the κ = 2 run (stable plant):

![rounding error along the run, kappa = 2](figures/sensitivity_stable_kappa_2_fp_error.png)

The generated double-precision eval is accurate: at κ = 2 its real error is
$(sci "$meas2") of max|u| ($(sci "$meas3") at κ = 3). The ε-model over-predicts it by a
factor of $(printf '%.1f' "$ratio_lo") to $(printf '%.1f' "$ratio_hi") over the sweep ($(printf '%.1f' "$ratio_all_lo") to $(printf '%.1f' "$ratio_all_hi") over all $ratio_all_n runs of
this page; \`tests/runtime_sensitivity_test.cpp\` asks for 1 to 20), but it follows its growth with κ over four
decades, so it is a usable, somewhat pessimistic estimate. The single-input
criterion of the safety rule is not a bound: ${crit_below:+it lies below the measured error at κ = $crit_below, and }it
can only be trusted with a margin (the threshold 1e-6 is $(printf '%.0f' "$margin")x above the worst
measured error of the sweep). The ε-model was
set up for errors the size of ε = 1e-7 (the K-filter and update-law
integration, Section 5.3), not for rounding.

EOF
  echo "## Closed-loop poles against κ (the thesis's k)"
  echo
  section "$out/sweep/report.md" "Closed-loop poles" | tail -n +2
  cat <<EOF
![closed-loop poles against kappa](figures/sensitivity_sweep_poles.png)

With numbers, from κ = $(q sweep '.runs[0].kappa') to κ = $(q sweep '.runs[-1].kappa') (log-log slopes over the sweep):
the fastest pole grows like κ^$(slope '.poles.fastest.abs'), max_t Dη₁ like
κ^$(slope '.max_D["eta[1]"]') and the measured rounding error like κ^$(slope '.fp_error.measured'):
the inputs and the rounding are amplified where the loop is fast. The filter
gains matter as much as κ: with k = (3, 3, 1) (K(s) = (s + 1)³) the fastest
pole at κ = 0.5 is $(printf '%.3g' "$(q k331 '.runs[0].poles.fastest.abs')") 1/s and at κ = 2
$(printf '%.3g' "$(q k331 '.runs[1].poles.fastest.abs')") 1/s, against $(printf '%.3g' "$(q thesis_stable '.runs[0].poles.fastest.abs')") and
$(printf '%.3g' "$(q thesis_stable '.runs[1].poles.fastest.abs')") with the thesis's k; the verdict of k = (3, 3, 1) at κ = 0.5 is
"$(q k331 '.runs[0].verdict')", of the thesis's k at κ = 0.5 "$(q thesis_stable '.runs[0].verdict')".

## Summary

EOF
  section "$out/sweep/report.md" "Summary" | tail -n +2
  echo "The unstable plant (a1 = −1), the thesis's k:"
  echo
  section "$out/thesis_unstable/report.md" "Summary" | grep '^- ' | sed 's/^- /- (a1 = −1) /'
  echo
  cat <<EOF
The paragraph above is the one \`tfsim --report sensitivity\` writes into
every report.md. Across all the runs of this page: η₁ is the input to protect, then η₂ and η₃.
An error of ε = 1e-7 in η₁ alone (the size of an integration error in the
K-filters, the thesis's motivation) moves u by $(printf '%.1f' "$d_lo")–$(printf '%.1f' "$d_hi") % of max|u| for
κ ≤ 1 and by $(printf '%.3g' "$d_15") to $(printf '%.3g' "$d_3") times max|u| for 1.5 ≤ κ ≤ 3. The report's
verdict (an input is unsafe above 10 % of max|u|, marginal above 1 %; rounding
below 1e-6) with the thesis's k: safe, or marginal, for κ = ${safe_sweep:-none of those tried}
(marginal: ${marginal_sweep:-none}); not safe for κ = ${unsafe_sweep:-none}; with
k = (3, 3, 1) safe for κ = ${safe331:-none}. κ = 0.5, which the thesis calls
harmless, is marginal: Dη₁ = $(sci "$t05") (thesis: 5.96e-2), a few percent of
max|u|, which the eye does not see in Figure 5.1; above κ = 1 the damage
grows like a high power of κ. Rounding in the
double-precision law is a different and much smaller matter: up to κ = 3 the
measured error and the ε-model stay below $(sci "$fp_max") of max|u| (rounding safe at
every κ: $fp_safe), so the law itself can be evaluated in double
precision at every κ tried; what must be accurate at κ > 1 are its inputs,
η above all.

## Where we differ from the thesis

- (5.21): the sign of the (y − y_r)η₁ term (above); everything else agrees
  with k = (12.26, 62.5, 135).
- Tables 5.1/5.2: within $w51 % / $w52 % with that k; with other gains the
  numbers change by orders of magnitude, and the thesis does not say its k.
- "For κ = 0.5 the propagated errors are not significant": by its own
  Table 5.1, a constant 1e-7 error in η₁ moves u by 6 % of max|u|: not
  visible, but not negligible either (our verdict: marginal).
- "Only ν_{1,12} ε κ^12 matters": true at κ = 2, not at κ = 0.5 (above).
- "The control signal is corrupted by noise arising from the computational
  process": not by rounding in the law, which stays at $(sci "$meas2") of max|u|
  at κ = 2, but by errors of ~1e-7 in its inputs (integration, measurement),
  which κ = 2 amplifies ${grow}x more than κ = 0.5.
EOF
} >"$docs/sensitivity.md"
echo "wrote $docs/sensitivity.md and $fig/sensitivity_*.png"
