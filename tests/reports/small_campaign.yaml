# A small campaign for the report tests: 6 samples of the built-in default, 20 s each,
# with initial offsets and a leader mass scaling drawn (docs/theory.md §8.10).
campaign:
  name: report_test
  scenario: builtin
  samples: 6
  seed: 5
  t_final: 20
  analyses: [simulate, lyapunov]
  vary:
    - field: initial.x
      distribution: {uniform: [-1, 1]}
    - field: params.m11
      vehicles: [leader]
      distribution: {uniform: [0.9, 1.1]}
