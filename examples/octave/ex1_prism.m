% The paper's Example 1 in Octave (or MATLAB) through the MEX gateway tsgflow_run:
%   octave-cli --eval "addpath(fullfile(pwd, 'build/octave')); run('examples/octave/ex1_prism.m')"
here = fileparts(mfilename('fullpath'));
r = tsgflow_run(fullfile(here, '..', 'paper', 'ex1_free_water.yaml'), ...
                struct('t_end', 2, 'output_dt', 0.01, 'method', 'dp45'));
top = squeeze(r.positions(:, 4, :));          % node 4: T x 3
printf('%d rows, %d steps, max bar-length error %.2g m\n', numel(r.t), ...
       r.summary.steps, r.summary.max_bar_length_error);
printf('node 4 at t = %g s: [%.6f %.6f %.6f] m\n', r.t(end), top(end, :));
printf('energy: initial %.6g J, final %.6g J\n', r.energy.total(1), r.energy.total(end));
