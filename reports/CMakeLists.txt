# The stability report (`auvform report`): its stages, the gnuplot figures,
# index.html, summary.md and the staged write of the report folder.
# docs/theory.md, embedded so that every report folder carries the account of the
# mathematics its verdicts refer to (index.html links it).
set(theory_doc ${PROJECT_SOURCE_DIR}/docs/theory.md)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/theory_text.cpp
  COMMAND ${CMAKE_COMMAND} -DINPUT=${theory_doc} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/theory_text.cpp
          -DSYMBOL=kTheoryMarkdown -P ${PROJECT_SOURCE_DIR}/scenario/embed_text.cmake
  DEPENDS ${theory_doc} ${PROJECT_SOURCE_DIR}/scenario/embed_text.cmake
  COMMENT "Embedding docs/theory.md"
  VERBATIM)

add_library(auvform_stability_report
  ${CMAKE_CURRENT_BINARY_DIR}/theory_text.cpp
  figure.cpp
  figures.cpp
  figures_adaptation.cpp
  figures_adversary.cpp
  figures_certificate.cpp
  figures_motion.cpp
  figures_o7.cpp
  figures_torque.cpp
  figures_tune.cpp
  report_campaign.cpp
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
  PUBLIC auvform_run auvform_tuning auvform_lyapunov auvform_verification auvform_adversary auvform_campaign CLI11::CLI11)
# Versions shown in the report's provenance (Ipopt is linked only by auvform_ipopt).
target_compile_definitions(auvform_stability_report PRIVATE
  AUVFORM_IPOPT_VERSION="${IPOPT_VERSION}" AUVFORM_YAML_CPP_VERSION="${yaml-cpp_VERSION}")
