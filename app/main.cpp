// auvform: simulation and verification of NN formation control of underactuated AUVs.
// Each subcommand lives in app/cmd_<name>.cpp and registers itself here.
#include "adversary/heap.hpp"
#include "app/commands.hpp"

int main(int argc, char** argv) {
  // The reverse-mode gradient's tape buffers (adversary/heap.hpp): a third of its time.
  auvform::adversary::KeepLargeBuffersInHeap();
  CLI::App app{"auvform: NN formation control of underactuated AUVs (Shojaei 2016)", "auvform"};
  auvform::cli::RegisterSimulate(app);
  auvform::cli::RegisterValidate(app);
  auvform::cli::RegisterLyapunov(app);
  auvform::cli::RegisterVerify(app);
  auvform::cli::RegisterCheckCertificate(app);
  auvform::cli::RegisterReport(app);
  auvform::cli::RegisterAdversary(app);
  auvform::cli::RegisterReplay(app);
  auvform::cli::RegisterTune(app);
  auvform::cli::RegisterCampaign(app);
  return auvform::cli::Run(app, argc, argv);
}
