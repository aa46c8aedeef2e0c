% Checks the MEX gateway against (6.1)-(6.4) of Meijaard et al. (2007):
%   octave --no-gui --quiet --eval "cd examples/octave; check_benchmark"
% after building whipple_mex (see whipple_mex.c). Exits 1 on a mismatch.
p = whipple_mex('benchmark');
[M, C1, K0, K2] = whipple_mex(p);
paper.M = [80.81722, 2.31941332208709; 2.31941332208709, 0.29784188199686];
paper.C1 = [0, 33.86641391492494; -0.85035641456978, 1.68540397397560];
paper.K0 = [-80.95, -2.59951685249872; -2.59951685249872, -0.80329488458618];
paper.K2 = [0, 76.59734589573222; 0, 2.65431523794604];
got = {M, C1, K0, K2};
names = {'M', 'C1', 'K0', 'K2'};
worst = 0;
for k = 1:4
  want = paper.(names{k});
  printf('%s =\n', names{k}); disp(got{k});
  worst = max(worst, max(max(abs(got{k} - want) ./ max(abs(want), 1))));
end
printf('largest difference from (6.1)-(6.4): %.2e\n', worst);
bad = p; bad.w = 0;
[status, message] = whipple_mex('validate', bad);
printf('w = 0: %d %s\n', status, message);
[ok_status, ok_message] = whipple_mex('validate', p);
if worst > 1e-13 || status != 2 || ~strncmp(message, 'w: ', 3) || ok_status != 0 || ~isempty(ok_message)
  exit(1);
end
