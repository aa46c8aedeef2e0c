% The analysis from Octave through the MEX gateway (see whipple_mex.c):
%   octave --no-gui --quiet --eval "cd examples/octave; check_analysis"
% prints the benchmark's eigenvalues at 0-10 m/s, v_w, v_c and the
% self-stable range, checks them against Meijaard et al. (2007), and that
% bad input is an error that says why. Exits 1 on a mismatch.
p = whipple_mex('benchmark');
lambda = whipple_mex('eigenvalues', p, 0:10);
v_w = whipple_mex('weave_speed', p);
v_c = whipple_mex('capsize_speed', p);
ranges = whipple_mex('stable_speeds', p);
disp(lambda);
printf('weave speed %.12f m/s, capsize speed %.12f m/s\n', v_w, v_c);
printf('self-stable %.12f < v < %.12f m/s\n', ranges(1, 1), ranges(1, 2));
ok = abs(v_w - 4.292382536341) < 1e-11 && abs(v_c - 6.024262015388) < 1e-11;
ok = ok && isequal(size(lambda), [11, 4]) && isequal(size(ranges), [1, 2]);
% Table 2 at 5 m/s: -14.07838969279822, -0.32286642900409,
% -0.77534188219585 +/- 4.46486771378823i.
at5 = sort(lambda(6, :));
ok = ok && abs(min(real(at5)) + 14.07838969279822) < 1e-12 && abs(max(abs(imag(at5))) - 4.46486771378823) < 1e-12;
bad = p; bad.w = 0;
try
  whipple_mex('weave_speed', bad);
  ok = false;
  printf('w = 0 gave no error\n');
catch err
  printf('w = 0: %s\n', err.message);
  ok = ok && ~isempty(strfind(err.message, 'w: the wheelbase must be positive'));
end
try
  whipple_mex('weave_sped', p);
  ok = false;
catch err
  printf('%s\n', err.message);
  ok = ok && ~isempty(strfind(err.message, 'the commands are benchmark, read, validate'));
end
if ~ok
  exit(1);
end
