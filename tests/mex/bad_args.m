function bad_args(name)
% BAD_ARGS  Every kind of bad argument to the MEX function NAME is an Octave
% error with its identifier NAME:..., caught here, and the session goes on
% (CTest mex, tests/mex.sh; docs/matlab.md).
  s = feval([name '_slots']);
  n_in = numel(s.in); n_par = numel(s.par); G = numel(s.groups);
  in = linspace(0.1, 0.9, n_in)';
  par = linspace(0.2, 1.1, n_par)';
  f = @(varargin) feval(name, varargin{:});
  u0 = f(in, par);
  n = 0;
  if n_par > 0
    n = n + expect(name, 'nargin', @() f(in));
  else
    assert(isequal(f(in), u0), 'bad_args: %s(in) differs from %s(in, [])', name, name);
  end
  n = n + expect(name, 'nargin', @() f());
  n = n + expect(name, 'nargin', @() f(in, par, 1));
  n = n + expect(name, 'nargout', @() too_many_outputs(f, G + 1, in, par));
  bad_types = {@single, @int32, @uint8, @(x) x > 0.5, @(x) char(65 + 0 * x), @num2cell, @(x) struct('x', x)};
  for k = 1:numel(bad_types)
    n = n + expect(name, 'notDouble', @() f(bad_types{k}(in), par));
    if n_par > 0, n = n + expect(name, 'notDouble', @() f(in, bad_types{k}(par))); end
  end
  n = n + expect(name, 'complex', @() f(complex(in, 1), par));
  n = n + expect(name, 'complex', @() f(complex(in, 0), par));
  n = n + expect(name, 'sparse', @() f(sparse(in), par));
  n = n + expect(name, 'numel', @() f(in(1:end - 1), par));
  n = n + expect(name, 'numel', @() f([in; 0], par));
  n = n + expect(name, 'numel', @() f([], par));
  n = n + expect(name, 'numel', @() f([in, in], par));
  if n_par > 0
    n = n + expect(name, 'complex', @() f(in, complex(par, 1)));
    n = n + expect(name, 'sparse', @() f(in, sparse(par)));
    n = n + expect(name, 'numel', @() f(in, par(1:end - 1)));
    n = n + expect(name, 'numel', @() f(in, []));
  else
    n = n + expect(name, 'numel', @() f(in, 1));
  end
  % Still alive, and a good call gives what it gave before.
  assert(isequal(f(in, par), u0), 'bad_args: %s changed after the errors', name);
  printf('%s: %d bad calls, each an error with its identifier; the session goes on\n', name, n);
end

function too_many_outputs(f, count, in, par)
  outs = cell(1, count);
  [outs{:}] = f(in, par);
end

function n = expect(name, id, call)
  try
    call();
  catch err
    if ~strcmp(err.identifier, [name ':' id])
      error('bad_args:id', 'bad_args: expected %s:%s, got ''%s'': %s', name, id, err.identifier, err.message);
    end
    % Octave puts the function's name before the gateway's message, once.
    if ~strncmp(err.message, [name ': '], numel(name) + 2) || strncmp(err.message, [name ': ' name ':'], 2 * numel(name) + 3)
      error('bad_args:message', 'bad_args: message ''%s'' is not ''%s: ...'' (once)', err.message, name);
    end
    n = 1;
    return;
  end
  error('bad_args:none', 'bad_args: %s: no error for a call that should raise %s:%s', name, name, id);
end
