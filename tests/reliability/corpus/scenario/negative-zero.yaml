# One AUV driven by step torques, no disturbance: a plain check of the 5-DOF
# model of docs/theory.md §1 against other implementations. Units: SI, angles in rad.
name: open_loop_step
seed: 1
controller: open_loop

integrator:
  method: rk4
  dt: -0.0                     # s
  t_final: 60                  # s
  output_dt: 0.1               # s

vehicles:
  - name: auv0
    # params and limits: the docs/theory.md §1 defaults
    initial:
      position: [0, 0, 0]      # m
      theta: 0                 # rad
      psi: 0                   # rad
      velocity: [0, 0, 0, 0, 0]  # u, v, w [m/s], q, r [rad/s]
    open_loop:
      tau_u: {type: step, time: 1, before: 0, after: 100}   # N
      tau_q: {type: constant, value: 0}                     # N·m
      tau_r: {type: step, time: 20, before: 0, after: 5}    # N·m
