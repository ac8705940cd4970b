# A report test scenario (tests/reports/) whose gains are too weak for its disturbance
# bound: a constant d = -d_bar makes the core loop of O7 diverge (docs/theory.md §6), so O7 is
# REFUTED with a replayable witness. One AUV, 20 s: too short for the adversary's default
# window, so the report shows that section as missing. Units: SI, rad.
name: report_refuted
description: "tests/reports: gains too weak for the disturbance bound, so O7 is REFUTED"
seed: 1
controller: formation
theta_max: 1.4                 # rad, pitch guard of docs/theory.md §1

integrator:                    # docs/theory.md §8: RK4, dt = 0.01 s, 400 s
  method: rk4
  dt: 0.01                     # s
  t_final: 20                  # s (too short for the default adversary window)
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
    kp: 1                      # N: with k_d = 1, k_p + k_d tanh(lambda) = 1.38 N < d_bar
    kd: 1                      # N  (the docs/theory.md §3 bound d_bar = 15.8 N of F_dist)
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
  - name: solo
    control: {leader: reference, offset: [0, 0, 0]}
    initial: {slot_offset: [3, -3, 2], theta: 0, psi: 0, velocity: [0, 0, 0, 0, 0]}
