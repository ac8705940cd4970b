# A certified saturation-free variant of the docs/theory.md §8 default: same vehicles,
# reference, disturbances and actuator limits (300 N, 150 N·m, 150 N·m); only the gains
# change, chosen with the saturation bound of docs/theory.md §4 so that `auvform verify` PROVES O3:
#   |tau_zeta,c,k| <= T = k_p + k_d + W_M sqrt(N_h+1) + rho_M = 25 + 25 + 5 sqrt(11) + 16
#                  = 82.58 N per axis,
#   sup |tau_u| = sqrt(3) T = 143.0 N <= 300,  sup |tau_q| = sqrt(3) L T = 143.0 N·m <= 150,
#   sup |tau_r| = sqrt(2) L T = 116.8 N·m <= 150
# (theta_max = 1.4 rad exceeds atan(1/sqrt 2), so the sqrt(3) attitude factor is attained).
# tau_q is the binding channel (L = 1 m): T must stay below 150/sqrt(3) = 86.6 N. rho_M = 16
# N covers the leader's F_dist bound of docs/theory.md §3 (15.8 N) but not the followers' whole
# disturbance part of F (35.9 N: their leader's disturbance enters through its
# acceleration), so for the followers the rho assumption of §5 is not covered by the
# disturbance bounds alone; the assumption check measures what the run needs. W_M = 5 caps the NN output at
# 16.6 N. Lambda = 1 (not in T) with V_M = 10, gamma_V = 10, gamma = 20 also makes the
# semi-global condition of §5 hold: c = 9.70 < min lambda * min k_p = 25 (O4 PROVED; its
# certified ultimate bound is loose, because alpha is set at the initial level V_bar_0).
# The price is control authority: about 83 N per zeta axis instead of 843 N.
# O7 (the core-loop region certificate) is INCONCLUSIVE here: with the followers' whole
# disturbance bound (35.9 N > k_d = 25 N) V_core has no provable level inside its box.
name: o3_proved
description: "docs/theory.md §8 with gains for which O3 (no saturation) is certified"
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
  # Gains: see the header.
  control:
    L: 1                       # m
    kp: 25                     # N   (default 40)
    kd: 25                     # N   (default 80)
    lambda: 1.0                # 1/s (default 0.4; not in the saturation bound)
    hidden: 10                 # N_h
    gamma_w: 20
    kappa_w: 0.01
    w_max: 5                   # W_M (default 200)
    gamma_v: 10                # (default 1)
    kappa_v: 0.01
    v_max: 10                  # V_M (default 30)
    gamma_rho: 20              # gamma (default 5)
    kappa_rho: 0.05
    rho_max: 16                # rho_M, N (default 60)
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

# Worst-case disturbance search of docs/theory.md §7 (`auvform adversary`, obligation O6). The
# default is sized to fit about 120 s on a 2-core machine, measured: one double
# simulation of the 12 s segment costs ~0.02-0.03 s; one AutoDiff pass (8 directions)
# costs ~14-15 simulations, dominated by the NN estimates (253 states per vehicle carrying
# 8 derivatives through the tuning laws). So the adversary acts where it matters: the
# formation converges under the scenario's own disturbance until `start`, then the search's
# piecewise-linear surge disturbance (the channel with the largest bound, 15 N of the
# 15.8 N F_dist bound of docs/theory.md §3) acts on every vehicle, 4 knots each (16 variables,
# 2 AutoDiff passes per gradient), and J averages sum_i |e_i|^2 over the last 6 s.
adversary:
  start: 68                    # s, the search's disturbance acts on [start, horizon]
  horizon: 80                  # s, T_h (<= integrator.t_final)
  knot_dt: 4                   # s, control points at 68, 72, 76, 80 s, |p| <= d_bar
  window: 6                    # s, T_w: J = (1/T_w) int_{T_h-T_w}^{T_h} sum_i |e_i|^2 dt
  vehicles: all                # or a list of names / indices
  channels: [u]                # among u, v, w, q, r; the others keep the scenario's disturbance
  objective: mean              # mean | terminal | peak (smooth p-norm over the window's steps)
  peak_exponent: 8             # p of the smooth peak
  starts: 2                    # seeded Ipopt starts
  budget: 22                   # s of wall time for all Ipopt starts; each baseline (random,
                               #   Nelder-Mead, CRS2) then gets the same measured simulations
  max_iter: 60                 # Ipopt iterations per start
  seed: 1                      # starts and baselines
  initial_offset: 0            # m, optional |offset| of each selected initial centre (0: off)
  parameter_perturbation: 0    # optional relative perturbation of masses/dampings (0: off)
  gradient_check: true         # AutoDiff vs central differences once (2n simulations)
