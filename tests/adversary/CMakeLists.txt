# The worst-case search (docs/theory.md §7): problem and gradients, search methods,
# witness files, O6, the cross-module law agreement, and the CLI end to end.
auvform_add_test(adversary_tests
  SOURCES adjoint_test.cpp problem_test.cpp reverse_test.cpp search_test.cpp witness_test.cpp o6_test.cpp law_agreement_test.cpp
          cli_test.cpp
  LIBS auvform_adversary)
add_dependencies(adversary_tests auvform)
