# The worst-case disturbance search (theory §7, O6; issue 6).
foreach(name problem search witness o6 law_agreement)
  auvform_add_test(adversary_${name}_test SOURCES ${name}_test.cpp LIBS auvform_adversary)
endforeach()
# Runs the built CLI (AUVFORM_BINARY).
auvform_add_test(adversary_cli_test SOURCES cli_test.cpp
                 LIBS auvform_common nlohmann_json::nlohmann_json)
add_dependencies(adversary_cli_test auvform)
