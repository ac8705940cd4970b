campaign:
  name: tiny_compare
  scenario: builtin
  samples: 3
  seed: 11
  t_final: 20
  analyses: [simulate, lyapunov, verify, adversary]
  verify_budget: 2
  adversary_iterations: 3
  adversary_budget: 30
  vary:
    - field: initial.x
      distribution: {uniform: [-1, 1]}
    - field: params.m11
      vehicles: [leader]
      distribution: {uniform: [0.9, 1.1]}
    - field: disturbance.u.phase
      shared: true
      distribution: {uniform: [0, 6.283185307179586]}
