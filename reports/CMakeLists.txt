# Outputs of a run: the trajectory recorder (trajectory.csv, summary statistics) and the
# atomic file writer shared by every command that writes files.
add_library(auvform_reports
  ../common/atomic_file.cpp
  trajectory_recorder.cpp
)
target_include_directories(auvform_reports PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(auvform_reports PUBLIC auvform_model nlohmann_json::nlohmann_json)

# The stability report of issue 7 (`auvform report`): its stages, the gnuplot figures,
# index.html, summary.md and the staged write of the report folder.
add_library(auvform_stability_report
  figure.cpp
  figures.cpp
  figures_adaptation.cpp
  figures_adversary.cpp
  figures_certificate.cpp
  figures_motion.cpp
  figures_o7.cpp
  figures_torque.cpp
  gnuplot.cpp
  html_page.cpp
  html_sections.cpp
  report_adversary.cpp
  report_bounds.cpp
  report_stages.cpp
  report_text.cpp
  report_verdicts.cpp
  report_writer.cpp
  staging_dir.cpp
  summary_text.cpp
  trace_view.cpp
)
target_include_directories(auvform_stability_report PUBLIC ${PROJECT_SOURCE_DIR})
find_package(CLI11 REQUIRED)
target_link_libraries(auvform_stability_report
  PUBLIC auvform_app auvform_lyapunov auvform_verification auvform_adversary CLI11::CLI11)
# Versions shown in the report's provenance (Ipopt is linked only by auvform_ipopt).
target_compile_definitions(auvform_stability_report PRIVATE
  AUVFORM_IPOPT_VERSION="${IPOPT_VERSION}" AUVFORM_YAML_CPP_VERSION="${yaml-cpp_VERSION}")
