% A generated prism in Octave (or MATLAB): tsgflow_generate, its static equilibrium under
% gravity with the bottom fixed, and its natural modes there.
%   octave-cli --eval "addpath(fullfile(pwd, 'build/octave')); run('examples/octave/prism_statics.m')"
f = [tempname() '.yaml'];
tsgflow_generate('prism', struct('gravity', 9.81, 'fix_bottom', true, 'name', 'prism'), f);
e = tsgflow_equilibrium(f);
printf('equilibrium: %d Newton iterations, residual %.2g N, top sinks %.4f mm\n', ...
       e.iterations, e.residual, 1e3 * (0.5 - mean(e.positions(4:6, 3))));
md = tsgflow_modes(f);
printf('mode %d: %.4f Hz, damping ratio %.3g\n', [1:numel(md.modes.frequency_hz); ...
       md.modes.frequency_hz'; md.modes.damping_ratio']);
delete(f);
