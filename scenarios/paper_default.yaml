# The default scenario of docs/theory.md §8 (a reconstruction, not the paper's own setup: only
# eqs. 1-6 of Shojaei 2016 survive). `auvform simulate` without a file runs this one
# (it is embedded into the binary at build time). Units: SI, angles in rad; see README.md.
name: paper_default
description: "docs/theory.md §8: 4 AUVs, helix reference, NN adaptive robust formation control"
seed: 1
controller: formation
theta_max: 1.4                 # rad, pitch guard of docs/theory.md §1

integrator:                    # docs/theory.md §8: RK4, dt = 0.01 s, 400 s
  method: rk4
  dt: 0.01                     # s
  t_final: 400                 # s
  output_dt: 0.1               # s, trajectory.csv sample interval

# Leader reference zeta_r(t) = [20 cos 0.05t, 20 sin 0.05t, 10 + 0.05t] m (docs/theory.md §8).
reference:
  type: helix
  center: [0, 0, 10]           # m, [c_x, c_y, z0]
  radius: 20                   # m
  angular_rate: 0.05           # rad/s
  phase: 0                     # rad
  climb_rate: 0.05             # m/s

defaults:
  # Do-Pan 5-DOF parameters of docs/theory.md §1.
  params: {m11: 215, m22: 265, m33: 265, m55: 80, m66: 80,
           d11: 70, d22: 100, d33: 100, d55: 50, d66: 50,
           d11q: 0, d22q: 0, d33q: 0, d55q: 0, d66q: 0,
           rho_g_nabla_gml: 36.26}            # kg, kg·m², kg/s, kg·m²/s, N·m
  limits: {tau_u: 300, tau_q: 150, tau_r: 150}  # N, N·m, N·m (docs/theory.md §1)
  # docs/theory.md §8: tau_wu = 10 + 5 sin 0.2t, tau_wv = 5 sin 0.1t, tau_ww = 5 cos 0.1t,
  # tau_wq = 2 sin 0.2t, tau_wr = 2 cos 0.2t; bounds d_bar = (15, 5, 5, 2, 2).
  disturbance:
    bound: [15, 5, 5, 2, 2]    # N, N, N, N·m, N·m
    u: {type: sinusoids, offset: 10, terms: [{amplitude: 5, frequency: 0.2, phase: 0}]}
    v: {type: sinusoids, terms: [{amplitude: 5, frequency: 0.1, phase: 0}]}
    w: {type: sinusoids, terms: [{amplitude: 5, frequency: 0.1, phase: 1.5707963267948966}]}
    q: {type: sinusoids, terms: [{amplitude: 2, frequency: 0.2, phase: 0}]}
    r: {type: sinusoids, terms: [{amplitude: 2, frequency: 0.2, phase: 1.5707963267948966}]}
  # Gains of docs/theory.md §8 (controller of docs/theory.md §4).
  control:
    L: 1                       # m
    kp: 40                     # N   (K_p = 40 I)
    kd: 80                     # N   (K_d = 80 I)
    lambda: 0.4                # 1/s (Lambda = 0.4 I)
    hidden: 10                 # N_h
    gamma_w: 20
    kappa_w: 0.01
    w_max: 200                 # W_M
    gamma_v: 1
    kappa_v: 0.01
    v_max: 30                  # V_M
    gamma_rho: 5               # gamma
    kappa_rho: 0.05
    rho_max: 60                # rho_M, N
    epsilon: 0.2               # m/s
    nn: true
    robust: true

# docs/theory.md §8: offsets Delta_1..3 in the earth frame, leader of all = vehicle 0; initial
# centres eta_1,i(0) = slot_i + slot_offset_i with slot_i = zeta_r(0) + Delta_i.
vehicles:
  - name: leader
    control: {leader: reference, offset: [0, 0, 0]}
    initial: {slot_offset: [3, -3, 2], theta: 0, psi: 0, velocity: [0, 0, 0, 0, 0]}
  - name: follower1
    control: {leader: 0, offset: [-6, 6, 0]}
    initial: {slot_offset: [-4, 2, -1], theta: 0, psi: 0.8, velocity: [0, 0, 0, 0, 0]}
  - name: follower2
    control: {leader: 0, offset: [-6, -6, 0]}
    initial: {slot_offset: [2, 4, 1], theta: 0, psi: 2.0, velocity: [0, 0, 0, 0, 0]}
  - name: follower3
    control: {leader: 0, offset: [-12, 0, 3]}
    initial: {slot_offset: [-3, -3, -2], theta: 0, psi: -0.5, velocity: [0, 0, 0, 0, 0]}

# Worst-case disturbance search of docs/theory.md §7 (`auvform adversary`, obligation O6):
# every channel (u, v, w, q, r) of every vehicle, piecewise linear with knots every 1 s on
# [40, 80] s, |p| <= d_bar: 4 x 5 x 41 = 820 variables. Why from 40 s (measured with the
# adjoint, the mean of sum_i |e_i|^2 over the last 6 s, three seeded points, knots from 10 s):
# the summed |dJ/dp| of a knot time is largest 3-5 s before T_h (1.5e-3), falls about ten
# times every 10 s going back, and from about 45 s on levels off at 3-5e-6 (0.3 % of the
# peak: the slow modes of the estimates, the same at 10 s as at 40 s); 40 s takes the whole
# fall and a stretch of the level. The formation converges under the scenario's own
# disturbance until `start` (computed once). One gradient by the hand-derived adjoint costs
# about 4.4 simulations of the 40 s stretch (~40 ms each). Two seeded Ipopt starts of 40
# iterations (about 17 s; the budget is counted in iterations, so an idle and a busy machine
# give the same witness), the baselines at Ipopt's simulations: about 70 s in all. 40
# iterations per start reach 0.4210 m^2 (dual infeasibility 0.012). Not converged: one start
# of 1,500 iterations from this disturbance (330-520 s) ends at 0.4112 m^2, dual infeasibility
# 5.3e-6 against Ipopt's tolerance 1e-7 (docs/theory.md 7.4). Nelder-Mead cannot start at 820 variables within the
# baselines' budget (its first simplex alone takes 821 simulations). The former default
# (surge only on [68, 80] s, 52 variables, one start of 15 iterations) found 0.2922 m^2.
adversary:
  start: 40                    # s, the search's disturbance acts on [start, horizon]
  horizon: 80                  # s, T_h (<= integrator.t_final)
  knot_dt: 1                   # s, control points at 40, 41, ..., 80 s, |p| <= d_bar
  window: 6                    # s, T_w: J = (1/T_w) int_{T_h-T_w}^{T_h} sum_i |e_i|^2 dt
  vehicles: all                # or a list of names / indices
  channels: [u, v, w, q, r]    # among u, v, w, q, r; the others keep the scenario's disturbance
  objective: mean              # mean | terminal | peak (smooth p-norm over the window's steps)
                               #   | late (smooth max over steps and vehicles of |e_i|^2)
  peak_exponent: 8             # p of the smooth peak
  starts: 2                    # seeded Ipopt starts (more: --starts N)
  budget: 60                   # s, a safety cap on the wall time of all Ipopt starts (reported
                               #   when it stops them); each baseline (random, Nelder-Mead, CRS2,
                               #   ESCH) then gets the same measured simulations
  max_iter: 40                 # Ipopt iterations per start: the budget, the same on a busy or
                               #   an idle machine
  seed: 1                      # starts and baselines
  initial_offset: 0            # m, optional |offset| of each selected initial centre (0: off)
  parameter_perturbation: 0    # optional relative perturbation of masses/dampings (0: off)
  gradient_check: true         # AutoDiff vs central differences once (2n simulations)
