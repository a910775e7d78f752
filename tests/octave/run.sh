#!/bin/bash
# tsgflow_run (the MEX gateway) under octave-cli gives the CLI's figures: the same output
# times, positions and velocities to 1e-12 as trajectory.csv, and the same step count as
# summary.json. Usage: run.sh OCTAVE_CLI TSGFLOW_BIN SOURCE_DIR MEX_DIR WORK_DIR
set -u
OCT=$1 BIN=$2 SRC=$3 MEX=$4 W=$5
rm -rf "$W" && mkdir -p "$W" || exit 1
M=$SRC/examples/paper/ex1_free_water.yaml
"$BIN" run "$M" -o "$W/cli" --t-end 0.3 --quiet || { echo "FAIL: tsgflow run"; exit 1; }
steps=$(grep -o '"steps": [0-9]*' "$W/cli/summary.json" | grep -o '[0-9]*$')
cd "$W" && "$OCT" --no-gui -q --eval "addpath('$MEX');
r = tsgflow_run('$M', struct('t_end', 0.3));
c = dlmread('$W/cli/trajectory.csv', ',', 1, 0);
T = rows(r.t); N = size(r.positions, 2);
p = reshape(permute(r.positions, [1 3 2]), T, []);
v = reshape(permute(r.velocities, [1 3 2]), T, []);
ok = T == rows(c) && max(abs(r.t - c(:,1))) <= 1e-12 && ...
     max(max(abs(p - c(:, 2:1+3*N)))) <= 1e-12 && max(max(abs(v - c(:, 2+3*N:1+6*N)))) <= 1e-12;
ok = ok && r.summary.steps == $steps && strcmp(r.summary.status, 'ok') && ...
     isequal(size(r.tensions), [T 9]) && numel(r.energy.total) == T;
% every field of tsg_energy (include/tsgflow.h), the fluid books adding up
ef = regexp(fileread('$SRC/include/tsgflow.h'), 'typedef struct \\{((?:(?!typedef)[\\s\\S])*?)\\} tsg_energy;', 'tokens', 'once');
ef = regexp(ef{1}, '^\\s*double\\s+(\\w+);', 'tokens', 'lineanchors'); ef = cellfun(@(c) c{1}, ef, 'UniformOutput', false);
ok = ok && isequal(sort(fieldnames(r.energy)), sort(ef(:))) && numel(ef) == 13 && ...
     max(abs(r.energy.work_fluid - r.energy.work_fluid_dissipation - r.energy.work_fluid_exchange)) <= 1e-9 && ...
     all(r.energy.work_fluid_dissipation <= 1e-12) && any(r.energy.fluid_kinetic > 0);
try
  tsgflow_run('$M', struct('t_end', 0.01, 'method', 'euler')); ok = false;
catch e
  ok = ok && ~isempty(strfind(e.message, 'rk4, verlet'));
end
try
  tsgflow_run('$SRC/tests/bad-input/bar-mass-string.yaml'); ok = false;
catch e
  ok = ok && ~isempty(strfind(e.message, 'bar 1: mass must be a number'));
end
printf('octave: %d rows, %d steps, ok = %d\n', T, r.summary.steps, ok);
fflush(stdout);
if ~ok, exit(1); end
" 2>&1 | grep -v "ignoring const execution_exception"
rc=${PIPESTATUS[0]}
[ "$rc" -eq 0 ] && echo "octave tsgflow_run: all checks passed"
exit "$rc"
