#!/usr/bin/env bash
# The paper's six models (Chen, Chen, Majji, Skelton, "Tensegrity system dynamics in
# fluids", §6; MODEL.md §5), each written by one `tsgflow generate` command. Run from
# anywhere; tests/cli/paper_examples_sync.sh checks that the shipped files match.
#
#   usage: bash examples/paper/GENERATE.sh [TSGFLOW_BIN [OUT_DIR]]
#   (defaults: build/tsgflow of this checkout, and this folder)
#
# The 3-bar prism of the paper: radii 0.25 m, height 0.5 m, twist 150° (bar length
# 0.6952 m), bars 0.5 kg with diameter 0.04 m, strings k = 2000 N/m, µ = 0.1 N·s/m,
# ct = cp = ca = 1 in water (ρ = 1000 kg/m³, µ = 1e-3 Pa·s), t_end = 5 s: all of these
# are the generator's defaults. Its default force densities are the self-stress with
# bar force density 15 N/m: 5√3 N/m top and bottom, 15 N/m vertical.
# Ex. 1 and 2 set the vertical strings to 5√3 as well (8.660254037844387 is 5√3 rounded
# to the nearest double) "to induce motion".
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
T=${1:-$here/../../build/tsgflow}
out=${2:-$here}
mkdir -p "$out"

"$T" generate prism --fix-bottom --gamma-vertical 8.660254037844387 --name ex1_free_vacuum -o "$out/ex1_free_vacuum.yaml"
"$T" generate prism --fix-bottom --gamma-vertical 8.660254037844387 --fluid water --name ex1_free_water -o "$out/ex1_free_water.yaml"
"$T" generate prism --fix-bottom --gamma-vertical 8.660254037844387 --fluid water --name ex2_water_still -o "$out/ex2_water_still.yaml"
"$T" generate prism --fix-bottom --gamma-vertical 8.660254037844387 --fluid water --flow-velocity 3,0,0 --name ex2_water_3ms -o "$out/ex2_water_3ms.yaml"
"$T" generate prism --lift 1 --gravity 9.81 --ground --name ex3_landing_vacuum -o "$out/ex3_landing_vacuum.yaml"
"$T" generate prism --lift 1 --gravity 9.81 --ground --fluid water --name ex3_landing_water -o "$out/ex3_landing_water.yaml"
