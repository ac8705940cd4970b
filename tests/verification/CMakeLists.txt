# --- Worst-case disturbance search (SPEC.md §7, O6; issue 6) -------------------------
auvform_add_test(verification_ipopt_adapter_test SOURCES ipopt_adapter_test.cpp
                 LIBS auvform_ipopt)
foreach(name adversary_problem adversary_search adversary_witness adversary_o6)
  auvform_add_test(verification_${name}_test SOURCES ${name}_test.cpp LIBS auvform_adversary)
endforeach()
auvform_add_test(verification_adversary_cli_test SOURCES adversary_cli_test.cpp
                 LIBS auvform_common nlohmann_json::nlohmann_json)
add_dependencies(verification_adversary_cli_test auvform)

# --- Interval verification of O1–O4, O7 and certificate.json (SPEC.md §6, issue 5) -------
auvform_add_test(verification_bnb_test SOURCES branch_and_bound_test.cpp
                 LIBS auvform_verification)
auvform_add_test(verification_interval_additions_test SOURCES interval_additions_test.cpp
                 LIBS auvform_verification)
auvform_add_test(verification_attitude_test SOURCES attitude_test.cpp
                 LIBS auvform_verification)
auvform_add_test(verification_obligations_test SOURCES obligations_test.cpp
                 LIBS auvform_verification auvform_app)
auvform_add_test(verification_disturbance_bound_test SOURCES disturbance_bound_test.cpp
                 LIBS auvform_verification auvform_app)
auvform_add_test(verification_certificate_test SOURCES certificate_test.cpp
                 LIBS auvform_verification auvform_app)
auvform_add_test(verification_verify_cli_test SOURCES verify_cli_test.cpp
                 LIBS auvform_common nlohmann_json::nlohmann_json)
add_dependencies(verification_verify_cli_test auvform)
