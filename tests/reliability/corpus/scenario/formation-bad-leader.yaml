name: f
controller: formation
integrator: {dt: 0.01, t_final: 1}
reference: {type: line, start: [0,0,0], velocity: [1,0,0]}
vehicles:
  - control: {leader: 1}
    initial: {slot_offset: [0,0,0]}
  - control: {leader: 99999999999999999999}
    initial: {slot_offset: [0,0,0]}
