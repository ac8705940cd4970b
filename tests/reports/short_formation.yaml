# A short formation scenario for the report tests (tests/reports/): the docs/theory.md §8 setup (a
# reconstruction, not the paper's own) with two AUVs, an 80 s horizon so that the default
# adversary window [68, 80] s fits, and smaller NN/robust bounds W_M, V_M, rho_M (kappa_V
# larger) so that the semi-global condition c < min lambda * min k_p of §5 holds and the
# report draws the envelope and the ultimate bound. Units: SI, rad.
name: report_short
description: "tests/reports: 2 AUVs, 80 s, gains for which the semi-global condition holds"
seed: 1
controller: formation
theta_max: 1.4                 # rad, pitch guard of docs/theory.md §1

integrator:                    # docs/theory.md §8: RK4, dt = 0.01 s, 400 s
  method: rk4
  dt: 0.01                     # s
  t_final: 80                  # s (the adversary horizon)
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
    w_max: 10                  # W_M: c = 5.16 W < min lambda * min k_p = 16 W
    gamma_v: 1
    kappa_v: 0.1
    v_max: 8                   # V_M
    gamma_rho: 5               # gamma
    kappa_rho: 0.05
    rho_max: 5                 # rho_M, N
    epsilon: 0.2               # m/s
    nn: true
    robust: true

# docs/theory.md §8: offsets Delta_1..3 in the earth frame, leader of all = vehicle 0; initial
# centres eta_1,i(0) = slot_i + slot_offset_i with slot_i = zeta_r(0) + Delta_i.
vehicles:
  - name: leader
    control: {leader: reference, offset: [0, 0, 0]}
    initial: {slot_offset: [3, -3, 2], theta: 0, psi: 0, velocity: [0, 0, 0, 0, 0]}
  - name: follower_1
    control: {leader: 0, offset: [-6, 6, 0]}
    initial: {slot_offset: [-4, 2, -1], theta: 0, psi: 0.8, velocity: [0, 0, 0, 0, 0]}

# The default search of docs/theory.md §7, with a small budget.
adversary:
  start: 68
  horizon: 80
  knot_dt: 4
  window: 6
  channels: [u]
  starts: 1
  budget: 2
