#!/usr/bin/env bash
# Runs every study and plot of scripts/reproduce with the binaries of BUILD_DIR into a
# scratch folder, then fails if the report template or the README references a figure that
# this pipeline no longer makes.
# Usage: pipeline_figures_test.sh SOURCE_DIR BUILD_DIR SCRATCH_DIR
set -euo pipefail
source_dir=$1 build_dir=$2 scratch=$3
rm -rf "$scratch"
"$source_dir/scripts/reproduce" --studies-only "$build_dir" "$scratch/data" "$scratch/figures"
/usr/bin/python3 "$source_dir/tests/papers/check_report_figures.py" "$scratch/figures" \
  "$source_dir/papers/lqr-decentralization/report.md.in" "$source_dir/README.md"
/usr/bin/python3 "$source_dir/papers/lqr-decentralization/build_report.py" "$scratch/data" \
  "$source_dir/papers/lqr-decentralization/report.md.in" "$scratch/report.md"
rm -rf "$scratch"
