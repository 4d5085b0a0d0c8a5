#!/bin/sh
# shipstab in a CI job (docs/ci.md): sweep the case with a small preset on 2 cores, compare
# its capsize boundary with a baseline sweep and fail the job when the ship got worse.
#
# Parameters, all environment variables:
#   CASE                the case file to check (required)
#   BASELINE_DIR        output directory of the baseline sweep (required); if it holds no
#                       finished sweep and BASELINE_CASE is set, the baseline is swept first
#   BASELINE_CASE       the baseline's case file (optional; e.g. the case of the target branch)
#   OUT                 this job's output directory                   (default: out/ci)
#   JOBS                worker processes                              (default: 2)
#   PRESET              sweep preset                                  (default: quick)
#   SHIPSTAB_CACHE_DIR  cache of the hydrodynamic (BEM) databases; keep it between jobs
#                                                                     (default: .shipstab-cache)
#   SHIPSTAB            the shipstab command                          (default: shipstab)
#   COMPARE_ARGS        more options for shipstab compare, e.g. "--require-kg 6.5 --at-hs 4"
#   GITHUB_STEP_SUMMARY set by GitHub Actions: the summary is appended to the job summary
#
# Exit status: 0 the gates pass, 1 a gate failed (the ship got worse), 2 bad input.
set -eu

: "${CASE:?set CASE to the case file}"
: "${BASELINE_DIR:?set BASELINE_DIR to the baseline sweep directory}"
OUT=${OUT:-out/ci}
JOBS=${JOBS:-2}
PRESET=${PRESET:-quick}
SHIPSTAB=${SHIPSTAB:-shipstab}
SHIPSTAB_CACHE_DIR=${SHIPSTAB_CACHE_DIR:-.shipstab-cache}
export SHIPSTAB_CACHE_DIR
COMPARE_ARGS=${COMPARE_ARGS:-}

start=$(date +%s)
mkdir -p "$SHIPSTAB_CACHE_DIR"
echo "ci: case $CASE, baseline $BASELINE_DIR, output $OUT, preset $PRESET, $JOBS job(s)," \
     "BEM cache $SHIPSTAB_CACHE_DIR"

if [ ! -f "$BASELINE_DIR/runs.parquet" ] && [ -n "${BASELINE_CASE:-}" ]; then
    echo "ci: no baseline sweep in $BASELINE_DIR: sweeping $BASELINE_CASE first"
    $SHIPSTAB sweep "$BASELINE_CASE" --preset "$PRESET" -j "$JOBS" -o "$BASELINE_DIR" \
        --quiet --force
fi

# --force: a rerun of the job in the same workspace replaces its own earlier output
$SHIPSTAB sweep "$CASE" --preset "$PRESET" -j "$JOBS" -o "$OUT" --quiet --force

status=0
# shellcheck disable=SC2086  # COMPARE_ARGS is a list of options
$SHIPSTAB compare "$BASELINE_DIR" "$OUT" --fail-on worse --markdown "$OUT/summary.md" \
    $COMPARE_ARGS || status=$?

if [ -n "${GITHUB_STEP_SUMMARY:-}" ] && [ -f "$OUT/summary.md" ]; then
    cat "$OUT/summary.md" >> "$GITHUB_STEP_SUMMARY"
fi
echo "ci: done in $(( $(date +%s) - start )) s, exit status $status" \
     "(0 pass, 1 a gate failed, 2 bad input)"
exit "$status"
