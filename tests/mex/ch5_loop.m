function ch5_loop(name, csv_file)
% CH5_LOOP  Thesis Chapter 5's closed loop simulated in Octave with ode45
% around the MEX controller NAME (tfgen --n 3 --rho 3 --known a0=0 --lang
% mex), against tfsim's trajectory.csv of the same run (CTest mex,
% tests/mex.sh; docs/matlab.md). The loop is runtime/tfloop's:
%   plant     y = b0/(s(s^2 + a2 s + a1)) u, observer form, b0 = 1, a2 = 1, a1 = 5, a0 = 0
%             x' = A x - a y + b u, y = x(1), a = [a2; a1; a0], b = [0; 0; b0]
%   filters   eta' = A0 eta + e_n y, lambda' = A0 lambda + e_n u, A0 = A - k e_1', K(s) = (s + 4)^3
%   laws      theta_hat' = theta_hat_dot, rho_hat' = rho_hat_dot (from NAME)
%   reference y_r = d0/D(s) 1, D = (s^2 + 2*0.7*4.9 s + 4.9^2)^2, phase vector yr[0..3]
%   gains     kappa = 0.5: c = d = 0.5, Gamma = 0.5 I, gamma = 0.5 (tfsim's defaults)
%   start     everything 0 but rho_hat(0) = 1
% The inputs and parameters are filled by slot name (NAME_slots). Errors
% unless |y - y_tfsim| <= 1e-6 at every sample time of the CSV.
  s = feval([name '_slots']);
  slot = @(names, x) find(strcmp(names, x));
  n = 3; q = 3;
  k = [12; 48; 64];
  a = [1; 5; 0]; b0 = 1;
  D = conv([1, 2 * 0.7 * 4.9, 4.9^2], [1, 2 * 0.7 * 4.9, 4.9^2]);  % highest power first
  kappa = 0.5;

  par = zeros(numel(s.par), 1);
  for i = 1:n, par(slot(s.par, sprintf('k[%d]', i))) = k(i); end
  for i = 1:3
    par(slot(s.par, sprintf('c[%d]', i))) = kappa;
    par(slot(s.par, sprintf('d[%d]', i))) = kappa;
  end
  for i = 1:q, par(slot(s.par, sprintf('Gamma[%d][%d]', i, i))) = kappa; end
  par(slot(s.par, 'gamma')) = kappa;
  par(slot(s.par, 'sgn_b')) = sign(b0);

  % State: x(1:3), eta(4:6), lambda(7:9), theta_hat(10:12), rho_hat(13), yr(14:17).
  ix = 1:3; ie = 4:6; il = 7:9; it = 10:12; ir = 13; iy = 14:17;
  in_y = slot(s.in, 'y');
  in_yr = cellfun(@(x) slot(s.in, x), {'yr[0]', 'yr[1]', 'yr[2]', 'yr[3]'});
  in_eta = cellfun(@(x) slot(s.in, x), {'eta[1]', 'eta[2]', 'eta[3]'});
  in_lambda = cellfun(@(x) slot(s.in, x), {'lambda[1]', 'lambda[2]', 'lambda[3]'});
  in_theta = cellfun(@(x) slot(s.in, x), {'theta_hat[1]', 'theta_hat[2]', 'theta_hat[3]'});
  in_rho = slot(s.in, 'rho_hat');
  A0 = [-k, [eye(n - 1); zeros(1, n - 1)]];
  en = [zeros(n - 1, 1); 1];
  L = struct('law', str2func(name), 'n_in', numel(s.in), 'par', par, 'a', a, 'b0', b0, 'D', D, 'A0', A0, ...
             'en', en, 'in_y', in_y, 'in_yr', in_yr, 'in_eta', in_eta, 'in_lambda', in_lambda, ...
             'in_theta', in_theta, 'in_rho', in_rho, 'ix', ix, 'ie', ie, 'il', il, 'it', it, 'ir', ir, 'iy', iy);

  csv = dlmread(csv_file, ',', 1, 0);  % t, y, yr, u, ...
  t = csv(:, 1);
  z0 = zeros(17, 1); z0(ir) = 1;
  opts = odeset('RelTol', 1e-11, 'AbsTol', 1e-13);
  [tt, zz] = ode45(@(t, z) loop_rhs(z, L), t, z0, opts);
  assert(numel(tt) == numel(t) && max(abs(tt - t)) == 0, 'ch5_loop: ode45 did not return the sample times');
  err = abs(zz(:, 1) - csv(:, 2));
  [worst, at] = max(err);
  printf('ch5_loop: %d samples over [0, %g] s: max |y - y_tfsim| = %.3g at t = %g (y = %.6f)\n', numel(t), t(end), ...
         worst, t(at), csv(at, 2));
  if ~(worst <= 1e-6)
    error('ch5_loop:differs', 'ch5_loop: y differs from tfsim by %.3g > 1e-6 at t = %g', worst, t(at));
  end
end

% The loop's right-hand side (runtime/tfloop/closed_loop.cpp, rhs), r = 1.
function dz = loop_rhs(z, L)
  y = z(1);
  in = zeros(L.n_in, 1);
  in(L.in_y) = y;
  in(L.in_yr) = z(L.iy);
  in(L.in_eta) = z(L.ie);
  in(L.in_lambda) = z(L.il);
  in(L.in_theta) = z(L.it);
  in(L.in_rho) = z(L.ir);
  [u, theta_hat_dot, rho_hat_dot] = L.law(in, L.par);
  dz = zeros(17, 1);
  dz(L.ix) = [z(2); z(3); 0] - L.a * y + [0; 0; L.b0 * u];
  dz(L.ie) = L.A0 * z(L.ie) + L.en * y;
  dz(L.il) = L.A0 * z(L.il) + L.en * u;
  dz(L.it) = theta_hat_dot;
  dz(L.ir) = rho_hat_dot;
  yr = z(L.iy);
  dz(L.iy) = [yr(2:4); L.D(5) * 1 - L.D(5:-1:2) * yr];
end
