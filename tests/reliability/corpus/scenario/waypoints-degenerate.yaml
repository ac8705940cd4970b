name: w
controller: formation
integrator: {dt: 0.01, t_final: 1}
reference: {type: waypoints, points: [[0,0,0],[0,0,0],[0,0,0]], speed: 1e-300, blend_time: 1e308}
vehicles:
  - initial: {slot_offset: [0,0,0]}
