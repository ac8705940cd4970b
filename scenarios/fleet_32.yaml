# 32 AUVs around the default helix (written by scripts/fleet-scenario 32 0.1 100):
# vehicle j has masses and inertias x (1 + 0.1 (2 frac(0.618034 j) - 1)). Units: SI, rad.
name: fleet_32
seed: 1
controller: formation
theta_max: 1.4
integrator: {method: rk4, dt: 0.01, t_final: 100, output_dt: 0.1}   # s
reference: {type: helix, center: [0, 0, 10], radius: 20, angular_rate: 0.05, phase: 0, climb_rate: 0.05}
defaults:
  params: {m11: 215, m22: 265, m33: 265, m55: 80, m66: 80, d11: 70, d22: 100, d33: 100, d55: 50, d66: 50,
           d11q: 0, d22q: 0, d33q: 0, d55q: 0, d66q: 0, rho_g_nabla_gml: 36.26}
  limits: {tau_u: 300, tau_q: 150, tau_r: 150}   # N, N*m, N*m
  disturbance:
    bound: [15, 5, 5, 2, 2]   # N, N, N, N*m, N*m
    u: {type: sinusoids, offset: 10, terms: [{amplitude: 5, frequency: 0.2, phase: 0}]}
    v: {type: sinusoids, terms: [{amplitude: 5, frequency: 0.1, phase: 0}]}
    w: {type: sinusoids, terms: [{amplitude: 5, frequency: 0.1, phase: 1.5707963267948966}]}
    q: {type: sinusoids, terms: [{amplitude: 2, frequency: 0.2, phase: 0}]}
    r: {type: sinusoids, terms: [{amplitude: 2, frequency: 0.2, phase: 1.5707963267948966}]}
  control: {L: 1, kp: 40, kd: 80, lambda: 0.4, hidden: 10, gamma_w: 20, kappa_w: 0.01, w_max: 200,
            gamma_v: 1, kappa_v: 0.01, v_max: 30, gamma_rho: 5, kappa_rho: 0.05, rho_max: 60,
            epsilon: 0.2, nn: true, robust: true}
vehicles:
  - name: leader
    control: {leader: reference, offset: [0, 0, 0]}
    params: {m11: 193.5000, m22: 238.5000, m33: 238.5000, m55: 72.0000, m66: 72.0000}
    initial: {slot_offset: [-1, -1, 0], theta: 0, psi: -0.6, velocity: [0, 0, 0, 0, 0]}
  - name: auv1
    control: {leader: 0, offset: [-6, -9, 0]}
    params: {m11: 220.0755, m22: 271.2558, m33: 271.2558, m55: 81.8885, m66: 81.8885}
    initial: {slot_offset: [0, 1, 0], theta: 0, psi: -0.3, velocity: [0, 0, 0, 0, 0]}
  - name: auv2
    control: {leader: 0, offset: [-6, -3, 0]}
    params: {m11: 203.6509, m22: 251.0116, m33: 251.0116, m55: 75.7771, m66: 75.7771}
    initial: {slot_offset: [1, 0, 0], theta: 0, psi: 0.0, velocity: [0, 0, 0, 0, 0]}
  - name: auv3
    control: {leader: 0, offset: [-6, 3, 0]}
    params: {m11: 230.2264, m22: 283.7674, m33: 283.7674, m55: 85.6656, m66: 85.6656}
    initial: {slot_offset: [-1, -1, 0], theta: 0, psi: 0.3, velocity: [0, 0, 0, 0, 0]}
  - name: auv4
    control: {leader: 0, offset: [-6, 9, 0]}
    params: {m11: 213.8018, m22: 263.5232, m33: 263.5232, m55: 79.5542, m66: 79.5542}
    initial: {slot_offset: [0, 1, 0], theta: 0, psi: 0.6, velocity: [0, 0, 0, 0, 0]}
  - name: auv5
    control: {leader: 0, offset: [-12, -9, 0]}
    params: {m11: 197.3773, m22: 243.2790, m33: 243.2790, m55: 73.4427, m66: 73.4427}
    initial: {slot_offset: [1, 0, 0], theta: 0, psi: -0.6, velocity: [0, 0, 0, 0, 0]}
  - name: auv6
    control: {leader: 0, offset: [-12, -3, 0]}
    params: {m11: 223.9528, m22: 276.0348, m33: 276.0348, m55: 83.3313, m66: 83.3313}
    initial: {slot_offset: [-1, -1, 0], theta: 0, psi: -0.3, velocity: [0, 0, 0, 0, 0]}
  - name: auv7
    control: {leader: 0, offset: [-12, 3, 0]}
    params: {m11: 207.5282, m22: 255.7906, m33: 255.7906, m55: 77.2198, m66: 77.2198}
    initial: {slot_offset: [0, 1, 0], theta: 0, psi: 0.0, velocity: [0, 0, 0, 0, 0]}
  - name: auv8
    control: {leader: 0, offset: [-12, 9, 0]}
    params: {m11: 234.1037, m22: 288.5464, m33: 288.5464, m55: 87.1084, m66: 87.1084}
    initial: {slot_offset: [1, 0, 0], theta: 0, psi: 0.3, velocity: [0, 0, 0, 0, 0]}
  - name: auv9
    control: {leader: 0, offset: [-18, -9, 0]}
    params: {m11: 217.6792, m22: 268.3022, m33: 268.3022, m55: 80.9969, m66: 80.9969}
    initial: {slot_offset: [-1, -1, 0], theta: 0, psi: 0.6, velocity: [0, 0, 0, 0, 0]}
  - name: auv10
    control: {leader: 0, offset: [-18, -3, 0]}
    params: {m11: 201.2546, m22: 248.0580, m33: 248.0580, m55: 74.8854, m66: 74.8854}
    initial: {slot_offset: [0, 1, 0], theta: 0, psi: -0.6, velocity: [0, 0, 0, 0, 0]}
  - name: auv11
    control: {leader: 0, offset: [-18, 3, 0]}
    params: {m11: 227.8301, m22: 280.8138, m33: 280.8138, m55: 84.7740, m66: 84.7740}
    initial: {slot_offset: [1, 0, 0], theta: 0, psi: -0.3, velocity: [0, 0, 0, 0, 0]}
  - name: auv12
    control: {leader: 0, offset: [-18, 9, 0]}
    params: {m11: 211.4055, m22: 260.5696, m33: 260.5696, m55: 78.6625, m66: 78.6625}
    initial: {slot_offset: [-1, -1, 0], theta: 0, psi: 0.0, velocity: [0, 0, 0, 0, 0]}
  - name: auv13
    control: {leader: 0, offset: [-24, -9, 0]}
    params: {m11: 194.9810, m22: 240.3254, m33: 240.3254, m55: 72.5511, m66: 72.5511}
    initial: {slot_offset: [0, 1, 0], theta: 0, psi: 0.3, velocity: [0, 0, 0, 0, 0]}
  - name: auv14
    control: {leader: 0, offset: [-24, -3, 0]}
    params: {m11: 221.5565, m22: 273.0812, m33: 273.0812, m55: 82.4396, m66: 82.4396}
    initial: {slot_offset: [1, 0, 0], theta: 0, psi: 0.6, velocity: [0, 0, 0, 0, 0]}
  - name: auv15
    control: {leader: 0, offset: [-24, 3, 0]}
    params: {m11: 205.1319, m22: 252.8370, m33: 252.8370, m55: 76.3282, m66: 76.3282}
    initial: {slot_offset: [-1, -1, 0], theta: 0, psi: -0.6, velocity: [0, 0, 0, 0, 0]}
  - name: auv16
    control: {leader: 0, offset: [-24, 9, 0]}
    params: {m11: 231.7074, m22: 285.5928, m33: 285.5928, m55: 86.2167, m66: 86.2167}
    initial: {slot_offset: [0, 1, 0], theta: 0, psi: -0.3, velocity: [0, 0, 0, 0, 0]}
  - name: auv17
    control: {leader: 0, offset: [-30, -9, 0]}
    params: {m11: 215.2829, m22: 265.3486, m33: 265.3486, m55: 80.1052, m66: 80.1052}
    initial: {slot_offset: [1, 0, 0], theta: 0, psi: 0.0, velocity: [0, 0, 0, 0, 0]}
  - name: auv18
    control: {leader: 0, offset: [-30, -3, 0]}
    params: {m11: 198.8583, m22: 245.1044, m33: 245.1044, m55: 73.9938, m66: 73.9938}
    initial: {slot_offset: [-1, -1, 0], theta: 0, psi: 0.3, velocity: [0, 0, 0, 0, 0]}
  - name: auv19
    control: {leader: 0, offset: [-30, 3, 0]}
    params: {m11: 225.4338, m22: 277.8602, m33: 277.8602, m55: 83.8823, m66: 83.8823}
    initial: {slot_offset: [0, 1, 0], theta: 0, psi: 0.6, velocity: [0, 0, 0, 0, 0]}
  - name: auv20
    control: {leader: 0, offset: [-30, 9, 0]}
    params: {m11: 209.0092, m22: 257.6160, m33: 257.6160, m55: 77.7709, m66: 77.7709}
    initial: {slot_offset: [1, 0, 0], theta: 0, psi: -0.6, velocity: [0, 0, 0, 0, 0]}
  - name: auv21
    control: {leader: 0, offset: [-36, -9, 0]}
    params: {m11: 235.5847, m22: 290.3718, m33: 290.3718, m55: 87.6594, m66: 87.6594}
    initial: {slot_offset: [-1, -1, 0], theta: 0, psi: -0.3, velocity: [0, 0, 0, 0, 0]}
  - name: auv22
    control: {leader: 0, offset: [-36, -3, 0]}
    params: {m11: 219.1602, m22: 270.1276, m33: 270.1276, m55: 81.5480, m66: 81.5480}
    initial: {slot_offset: [0, 1, 0], theta: 0, psi: 0.0, velocity: [0, 0, 0, 0, 0]}
  - name: auv23
    control: {leader: 0, offset: [-36, 3, 0]}
    params: {m11: 202.7356, m22: 249.8834, m33: 249.8834, m55: 75.4365, m66: 75.4365}
    initial: {slot_offset: [1, 0, 0], theta: 0, psi: 0.3, velocity: [0, 0, 0, 0, 0]}
  - name: auv24
    control: {leader: 0, offset: [-36, 9, 0]}
    params: {m11: 229.3111, m22: 282.6392, m33: 282.6392, m55: 85.3251, m66: 85.3251}
    initial: {slot_offset: [-1, -1, 0], theta: 0, psi: 0.6, velocity: [0, 0, 0, 0, 0]}
  - name: auv25
    control: {leader: 0, offset: [-42, -9, 0]}
    params: {m11: 212.8865, m22: 262.3950, m33: 262.3950, m55: 79.2136, m66: 79.2136}
    initial: {slot_offset: [0, 1, 0], theta: 0, psi: -0.6, velocity: [0, 0, 0, 0, 0]}
  - name: auv26
    control: {leader: 0, offset: [-42, -3, 0]}
    params: {m11: 196.4620, m22: 242.1509, m33: 242.1509, m55: 73.1021, m66: 73.1021}
    initial: {slot_offset: [1, 0, 0], theta: 0, psi: -0.3, velocity: [0, 0, 0, 0, 0]}
  - name: auv27
    control: {leader: 0, offset: [-42, 3, 0]}
    params: {m11: 223.0375, m22: 274.9067, m33: 274.9067, m55: 82.9907, m66: 82.9907}
    initial: {slot_offset: [-1, -1, 0], theta: 0, psi: 0.0, velocity: [0, 0, 0, 0, 0]}
  - name: auv28
    control: {leader: 0, offset: [-42, 9, 0]}
    params: {m11: 206.6129, m22: 254.6625, m33: 254.6625, m55: 76.8792, m66: 76.8792}
    initial: {slot_offset: [0, 1, 0], theta: 0, psi: 0.3, velocity: [0, 0, 0, 0, 0]}
  - name: auv29
    control: {leader: 0, offset: [-48, -9, 0]}
    params: {m11: 233.1884, m22: 287.4183, m33: 287.4183, m55: 86.7678, m66: 86.7678}
    initial: {slot_offset: [1, 0, 0], theta: 0, psi: 0.6, velocity: [0, 0, 0, 0, 0]}
  - name: auv30
    control: {leader: 0, offset: [-48, -3, 0]}
    params: {m11: 216.7639, m22: 267.1741, m33: 267.1741, m55: 80.6563, m66: 80.6563}
    initial: {slot_offset: [-1, -1, 0], theta: 0, psi: -0.6, velocity: [0, 0, 0, 0, 0]}
  - name: auv31
    control: {leader: 0, offset: [-48, 3, 0]}
    params: {m11: 200.3393, m22: 246.9299, m33: 246.9299, m55: 74.5449, m66: 74.5449}
    initial: {slot_offset: [0, 1, 0], theta: 0, psi: -0.3, velocity: [0, 0, 0, 0, 0]}
