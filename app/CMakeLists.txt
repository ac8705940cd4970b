# The auvform command line: one cmd_<name>.cpp per subcommand, nothing else (the layers
# below do the work; scripts/check-layers).
find_package(CLI11 REQUIRED)
add_executable(auvform
  main.cpp
  cli.cpp
  cmd_simulate.cpp
  cmd_validate.cpp
  cmd_lyapunov.cpp
  cmd_verify.cpp
  cmd_check_certificate.cpp
  cmd_report.cpp
  cmd_adversary.cpp
  cmd_replay.cpp
  cmd_tune.cpp
  cmd_campaign.cpp
)
# MPI first: Ipopt's sequential MUMPS (libdmumps_seq) carries placeholder MPI functions, and the
# dynamic linker binds each MPI symbol to the first library that defines it. CMake orders
# the libraries itself, so libmpi goes in as a link option, ahead of every library
# (campaign/mpi_runner.cpp checks the ranks at start).
if(MPI_CXX_FOUND)
  target_link_options(auvform PRIVATE "LINKER:--no-as-needed" ${MPI_CXX_LIBRARIES})
endif()
target_link_libraries(auvform PRIVATE auvform_stability_report auvform_run
  auvform_lyapunov auvform_verification auvform_adversary auvform_tuning auvform_campaign CLI11::CLI11)
# Every command parses CLI11 (header-only, ~6 s a translation unit): precompile it with the
# tree's common headers.
if(TARGET auvform_pch)
  target_precompile_headers(auvform PRIVATE ${AUVFORM_PCH_HEADERS} <CLI/CLI.hpp>)
endif()
