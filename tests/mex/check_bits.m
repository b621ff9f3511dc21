function check_bits(name, data_file, manifest_file)
% CHECK_BITS  The MEX function NAME against the C++ eval, bit for bit
% (CTest mex, tests/mex.sh; docs/matlab.md).
%   check_bits(NAME, DATA_FILE, MANIFEST_FILE): DATA_FILE is what
%   tests/mex/driver.cpp wrote from NAME.hpp (N_IN, N_PAR, N_OUT, P, then per
%   point in, par, out as raw doubles). Checks that NAME_slots() has the
%   manifest's slot names and groups, that [g1, ..., gG] = NAME(in, par) is
%   the C++ out split into the groups, column vectors of the right lengths,
%   with the same 64 bits in every entry (NaN and signed zeros included), and
%   that u = NAME(in, par) and a row vector in give the same. Errors otherwise.
  fid = fopen(data_file, 'r');
  d = fread(fid, Inf, 'double');
  fclose(fid);
  n_in = d(1); n_par = d(2); n_out = d(3); P = d(4);
  assert(numel(d) == 4 + P * (n_in + n_par + n_out), 'check_bits: %s has the wrong size', data_file);

  m = jsondecode(fileread(manifest_file));
  if ~isfield(m, 'in')  % tfgen lmi|sos: the problem's states in, its inputs out, no parameters
    m.in = m.problem.states; m.par = {}; m.out = m.problem.inputs;
  end
  s = feval([name '_slots']);
  same_names(s.in, m.in, 'in');
  same_names(s.par, m.par, 'par');
  same_names(s.out, m.out, 'out');
  base = regexprep(s.out, '\[.*$', '');
  [groups, first] = unique(base, 'stable');
  same_names(s.groups, groups, 'groups');
  counts = diff([first(:); numel(base) + 1]);
  G = numel(groups);

  finite = 0;
  for p = 1:P
    off = 4 + (p - 1) * (n_in + n_par + n_out);
    in = d(off + (1:n_in));
    par = d(off + n_in + (1:n_par));
    expected = d(off + n_in + n_par + (1:n_out));
    outs = cell(1, G);
    [outs{:}] = feval(name, in, par);
    for k = 1:G
      if ~isequal(size(outs{k}), [counts(k), 1])
        error('check_bits:size', '%s: output %d (%s) is %dx%d, not %dx1', name, k, groups{k}, ...
              size(outs{k}, 1), size(outs{k}, 2), counts(k));
      end
    end
    got = vertcat(outs{:});
    bad = find(typecast(got, 'uint64') ~= typecast(expected, 'uint64'));
    if ~isempty(bad)
      error('check_bits:bits', '%s: point %d, out[%d] (%s) = %.17g from the MEX, %.17g from C++', name, p, ...
            bad(1) - 1, s.out{bad(1)}, got(bad(1)), expected(bad(1)));
    end
    u = feval(name, in', par');  % one output, row vectors
    assert(isequal(typecast(u, 'uint64'), typecast(outs{1}, 'uint64')), 'check_bits: %s(in'', par'') differs', name);
    finite = finite + all(isfinite(expected));
  end
  printf('%s: %d points (%d with every output finite), %d outputs in %d groups: MEX = C++ bit for bit\n', ...
         name, P, finite, n_out, G);
end

function same_names(got, expected, what)
  if isempty(expected), expected = {}; end
  if ~iscell(got) || ~isequal(got(:), expected(:))
    error('check_bits:slots', 'NAME_slots(): %s differs from the manifest', what);
  end
end
