name: x
controller: |
  open_loop
  second line
integrator: {dt: 0.01, t_final: 1}
vehicles:
  - initial: {position: [0, 0, 0]}
