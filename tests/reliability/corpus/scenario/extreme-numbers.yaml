name: extreme
controller: open_loop
theta_max: 1.5707963267948965
integrator: {method: adaptive, dt: 1e-300, t_final: 1e308, output_dt: 1e301, rtol: 1e-300, atol: 1e-300}
vehicles:
  - params: {m11: 1e-308, m22: 1e308, m33: 4.9e-324, m55: 1, m66: 1}
    limits: {tau_u: 1e308, tau_q: 4.9e-324, tau_r: 1}
    initial: {position: [1e308, -1e308, 0], theta: -1.5707963267948963, velocity: [1e308, 0, 0, 0, 0]}
