# The example campaign (README "auvform campaign", docs/theory.md §8.10): 240 samples around
# the built-in default scenario (scenarios/paper_default.yaml). Each sample offsets every
# vehicle's initial position and heading, scales its surge mass and damping by up to ±10 %,
# and scales and shifts the surge wave disturbance. Each sample is simulated over 200 s (half
# the default's, so the late error is max ||e|| over t >= 100 s) and checked by the Lyapunov
# monitor (its sampled assumption checks).
#   ./auvform campaign scenarios/campaign_default.yaml --out out/campaign
#   mpirun -np 2 ./auvform campaign scenarios/campaign_default.yaml --out out/campaign
campaign:
  name: campaign_default
  scenario: builtin              # the built-in default; or a path relative to this file
  samples: 240
  seed: 2026                     # sample k draws from a seed of (seed, k) alone
  t_final: 200                   # s (the base scenario's is 400)
  analyses: [simulate, lyapunov] # also: verify, adversary (each with a budget per sample)
  verify_budget: 10              # s per sample, when verify is listed
  adversary_iterations: 10       # Ipopt iterations per sample, when adversary is listed: its
                                 #   budget, so a busy machine gives the same J* as an idle one
  adversary_budget: 30           # s per sample, the wall-time safety cap of that search
  vary:
    - field: initial.x           # m, added to each vehicle's initial x
      distribution: {uniform: [-2, 2]}
    - field: initial.y           # m
      distribution: {uniform: [-2, 2]}
    - field: initial.psi         # rad, added to the initial heading
      distribution: {normal: [0, 0.2]}
    - field: params.m11          # scale of the surge mass
      distribution: {uniform: [0.9, 1.1]}
    - field: params.d11          # scale of the linear surge damping
      distribution: {uniform: [0.9, 1.1]}
    - field: disturbance.u.amplitude   # scale of the surge wave (one draw for the fleet)
      shared: true
      distribution: {uniform: [0.5, 1.0]}
    - field: disturbance.u.phase       # rad, added to the surge wave's phases (one draw)
      shared: true
      distribution: {uniform: [0, 6.283185307179586]}
