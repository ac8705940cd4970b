# --- Interval verification of O1–O4, O7 and certificate.json (docs/theory.md §6, issue 5) -------
auvform_add_test(verification_bnb_test SOURCES branch_and_bound_test.cpp
                 LIBS auvform_verification)
auvform_add_test(verification_interval_additions_test SOURCES interval_additions_test.cpp
                 LIBS auvform_verification)
auvform_add_test(verification_attitude_test SOURCES attitude_test.cpp
                 LIBS auvform_verification)
auvform_add_test(verification_obligations_test SOURCES obligations_test.cpp
                 LIBS auvform_verification auvform_scenario)
auvform_add_test(verification_disturbance_bound_test SOURCES disturbance_bound_test.cpp
                 LIBS auvform_verification auvform_scenario)
auvform_add_test(verification_certificate_test SOURCES certificate_test.cpp
                 LIBS auvform_verification auvform_scenario)
auvform_add_test(verification_verify_cli_test SOURCES verify_cli_test.cpp
                 LIBS auvform_common nlohmann_json::nlohmann_json)
add_dependencies(verification_verify_cli_test auvform)
# Typed obligation results (issue 12): round trips, renamed keys, recipe-checked views.
auvform_add_test(verification_results_test SOURCES results_test.cpp LIBS auvform_verification)
