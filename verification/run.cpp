#include "verification/run.hpp"

#include <algorithm>
#include <chrono>

#include "common/interrupt.hpp"
#include "verification/obligations.hpp"
#include "verification/results.hpp"

namespace auvform {
namespace verification {

std::string GroupSuffix(const VehicleGroup& group) {
  return group.tag.empty() ? "" : "/" + group.tag;
}

namespace {

/// The first group's O1 sector box: O4's {V ≤ V̄} box when certified, else O7's box B.
SectorBox ChooseSectorBox(const VehicleGroup& group, const Obligation& o4) {
  SectorBox box;
  if (o4.verdict == Verdict::kProved) {
    const O4Claims claims = O4Claims::FromJson(o4.claims);
    box.e_bar = claims.e_bar->hi;
    box.r_bar = claims.r_bar->hi;
    box.source = "the semi-global level set {V <= V_bar} of " + o4.id;
    return box;
  }
  Eigen::Vector3d e_bar, r_bar;
  DefaultCoreBox(group, &e_bar, &r_bar);
  box.e_bar = e_bar.maxCoeff();
  box.r_bar = r_bar.maxCoeff();
  box.source = "the O7 box B (O4 has no semi-global level)";
  return box;
}

}  // namespace

VerifyResult RunAllObligations(const VerificationInputs& in, const VerifyOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  BnbOptions bnb;
  bnb.threads = options.threads;
  bnb.time_budget = std::max(0.5, options.budget_seconds / 12.0);
  bnb.deadline = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                             std::chrono::duration<double>(options.budget_seconds));
  VerifyResult result;
  auto add = [&](std::vector<Obligation> list) {
    for (auto& o : list) result.obligations.push_back(std::move(o));
  };
  add(RunO1General(bnb));
  for (const VehicleGroup& group : in.groups) {
    // After Ctrl-C every further search would end at once, but 30 groups of O2–O7 set-up
    // still cost about a second: stop here and say which groups were left (issue 8).
    if (InterruptRequested()) {
      std::string vehicles;
      for (int v : group.vehicles) vehicles += (vehicles.empty() ? "" : ",") + std::to_string(v);
      result.groups_not_evaluated.push_back(group.tag.empty() ? "vehicles " + vehicles : group.tag);
      continue;
    }
    add(RunO2(in, group, bnb));
    std::vector<Obligation> o3 = RunO3(in, group, bnb);
    bool box_free = true, joint_free = true;
    for (const auto& o : o3) {
      const bool proved = o.verdict == Verdict::kProved;
      (o.recipe == recipe::kO3Box ? box_free : joint_free) &= proved;
    }
    add(std::move(o3));
    Obligation o4 = RunO4(group, box_free || joint_free);
    add(RunO1Sectors(ChooseSectorBox(group, o4), GroupSuffix(group), bnb));
    result.obligations.push_back(std::move(o4));
    add(RunO7(group, bnb));
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace verification
}  // namespace auvform
