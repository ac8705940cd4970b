#include "verification/run.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>

#include "common/interrupt.hpp"
#include "verification/hypotheses.hpp"
#include "verification/obligations.hpp"
#include "verification/obligations_o8.hpp"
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

std::string GroupName(const VehicleGroup& group) {
  std::string vehicles;
  for (int v : group.vehicles) vehicles += (vehicles.empty() ? "" : ",") + std::to_string(v);
  return group.tag.empty() ? "vehicles " + vehicles : group.tag;
}

std::vector<Obligation> DescribeAllObligations(const VerificationInputs& in,
                                               const std::function<Verdict(const std::string&)>& verdict_of,
                                               const std::set<std::string>& skipped,
                                               const std::function<nlohmann::json(const std::string&)>& claims_of) {
  std::vector<Obligation> out = DescribeO1General();
  auto add = [&](std::vector<Obligation> list) {
    for (auto& o : list) out.push_back(std::move(o));
  };
  for (const VehicleGroup& group : in.groups) {
    if (skipped.count(GroupName(group))) continue;
    add(DescribeO2(in, group));
    std::vector<Obligation> o3 = DescribeO3(in, group);
    bool box_free = true, joint_free = true;
    for (const auto& o : o3) {
      (o.recipe == recipe::kO3Box ? box_free : joint_free) &= verdict_of(o.id) == Verdict::kProved;
    }
    add(std::move(o3));
    // O4 is formula-only: its derived verdict picks the sector box, as in RunAllObligations.
    Obligation o4 = RunO4(group, (box_free || joint_free) && !group.compensation);
    add(DescribeO1Sectors(ChooseSectorBox(group, o4), GroupSuffix(group)));
    // O8 before nn_budget (its box is part of Omega), both before O4 (its A0 and A_NN).
    Obligation o8 = DescribeO8(in, group, o4);
    o8.verdict = verdict_of(o8.id);
    if (claims_of) o8.claims = claims_of(o8.id);
    out.push_back(o8);
    out.push_back(DescribeNnBudget(group, o8));
    if (group.compensation) {
      for (int k = 0; k < 3; ++k) {
        out.push_back(DescribeO3Comp(group, o8, k, FindCompensationBase(GroupSuffix(group), k, verdict_of,
                                                                        claims_of)));
      }
    }
    out.push_back(std::move(o4));
    add(DescribeO7(group));
  }
  return out;
}

namespace {

BnbOptions MakeBnbOptions(const VerifyOptions& options, std::chrono::steady_clock::time_point start) {
  BnbOptions bnb;
  bnb.threads = options.threads;
  bnb.time_budget = std::max(0.5, options.budget_seconds / 12.0);
  bnb.deadline = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                             std::chrono::duration<double>(options.budget_seconds));
  return bnb;
}

/// One vehicle group's obligations, their hypotheses not yet derived.
std::vector<Obligation> RunGroup(const VerificationInputs& in, const VehicleGroup& group, const BnbOptions& bnb) {
  std::vector<Obligation> out = RunO2(in, group, bnb);
  std::vector<Obligation> o3 = RunO3(in, group, bnb);
  bool box_free = true, joint_free = true;
  for (const auto& o : o3) {
    const bool proved = o.verdict == Verdict::kProved;
    (o.recipe == recipe::kO3Box ? box_free : joint_free) &= proved;
  }
  // With the compensation, O3's channels bound only the paper's terms (O3.comp adds J^T F_hat).
  std::array<CompensationBase, 3> bases;
  if (group.compensation) {
    auto find = [&o3](const std::string& id) -> const Obligation* {
      for (const Obligation& o : o3) {
        if (o.id == id) return &o;
      }
      return nullptr;
    };
    auto verdict_of = [&find](const std::string& id) {
      const Obligation* o = find(id);
      return o ? o->verdict : Verdict::kInconclusive;
    };
    auto claims_of = [&find](const std::string& id) {
      const Obligation* o = find(id);
      return o ? o->claims : nlohmann::json();
    };
    for (int k = 0; k < 3; ++k) bases[static_cast<std::size_t>(k)] = FindCompensationBase(GroupSuffix(group), k, verdict_of, claims_of);
  }
  for (auto& o : o3) out.push_back(std::move(o));
  Obligation o4 = RunO4(group, (box_free || joint_free) && !group.compensation);
  // O4's lemmas run first: the sector bounds on the box of its level set, then O4 itself
  // with the verdicts of O1, O2, O3 as its hypotheses.
  for (auto& o : RunO1Sectors(ChooseSectorBox(group, o4), GroupSuffix(group), bnb)) out.push_back(std::move(o));
  // O8 on O4's level box, then O4.nn_budget on Omega (O4's level box x O8's box x the
  // reference's ranges), both before O4: its hypotheses A0 and A_NN are their verdicts.
  Obligation o8 = RunO8(in, group, o4, bnb);
  Obligation nn_budget = RunNnBudget(group, o8, bnb);
  std::vector<Obligation> o3_comp;  // on Omega, which needs O4's level box and O8's box
  for (int k = 0; k < 3 && group.compensation; ++k) {
    o3_comp.push_back(DescribeO3Comp(group, o8, k, bases[static_cast<std::size_t>(k)]));
    SearchO3Comp(bnb, &o3_comp.back());
  }
  out.push_back(std::move(o8));
  out.push_back(std::move(nn_budget));
  for (auto& o : o3_comp) out.push_back(std::move(o));
  out.push_back(std::move(o4));
  for (auto& o : RunO7(group, bnb)) out.push_back(std::move(o));
  return out;
}

std::string TransferText(const std::vector<Obligation>& list) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& o : list) j.push_back(TransferJson(o));
  return j.dump();
}

/// Task k's obligations (see VerifyOptions::map), their hypotheses not yet derived.
std::vector<Obligation> RunTask(const VerificationInputs& in, const BnbOptions& bnb, int k) {
  if (k == 0) return RunO1General(bnb);
  if (k < 1 || k > static_cast<int>(in.groups.size())) {
    throw std::out_of_range("verify: no task " + std::to_string(k) + " (the scenario has " +
                            std::to_string(in.groups.size()) + " vehicle groups)");
  }
  const VehicleGroup& group = in.groups[static_cast<std::size_t>(k - 1)];
  // Progress when there are several groups (30 take the whole budget), and a line a caller
  // can wait for: after it, this group's searches are running.
  if (in.groups.size() > 1) {
    std::fprintf(stderr, "auvform verify: vehicle group %d/%zu (%s): O2, O3, O1 sectors, O8, O4.nn_budget, O4, O7\n",
                 k, in.groups.size(), GroupName(group).c_str());
  }
  return RunGroup(in, group, bnb);
}

}  // namespace

mpi::Task VerifyTask(const VerificationInputs& in, const VerifyOptions& options) {
  // The deadline counts from the first task: a worker rank makes its task function at
  // start, and `report` reaches its verification stage only after the simulations.
  auto bnb = std::make_shared<std::optional<BnbOptions>>();
  return [&in, options, bnb](int k) {
    if (!*bnb) *bnb = MakeBnbOptions(options, std::chrono::steady_clock::now());
    return TransferText(RunTask(in, **bnb, k));
  };
}

VerifyResult RunAllObligations(const VerificationInputs& in, const VerifyOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const BnbOptions bnb = MakeBnbOptions(options, start);
  const int count = 1 + static_cast<int>(in.groups.size());
  // Each task's obligations; a task Ctrl-C left out stays empty (a group always has some).
  std::vector<std::vector<Obligation>> tasks(static_cast<std::size_t>(count));
  if (options.map) {
    const std::vector<std::string> texts = options.map(count, VerifyTask(in, options));
    for (int k = 0; k < count; ++k) {
      if (texts.at(static_cast<std::size_t>(k)).empty()) continue;
      for (const auto& j : nlohmann::json::parse(texts[static_cast<std::size_t>(k)])) {
        tasks[static_cast<std::size_t>(k)].push_back(ObligationFromTransfer(j));
      }
    }
  } else {
    for (int k = 0; k < count; ++k) {
      // After Ctrl-C every further search would end at once, but 30 groups of O2–O7 set-up
      // still cost about a second: stop here and say which groups were left.
      if (k > 0 && InterruptRequested()) break;
      tasks[static_cast<std::size_t>(k)] = RunTask(in, bnb, k);
    }
  }
  // O1's general lemmas always run (every certificate has them; after Ctrl-C they end at once).
  if (tasks[0].empty()) tasks[0] = RunTask(in, bnb, 0);
  VerifyResult result;
  EarlierObligations earlier;
  // Every obligation gets its hypotheses from the ones before it (verification/hypotheses.hpp),
  // exactly as check-certificate re-derives them, in the order of the single-process run.
  auto push = [&](Obligation o) {
    o.hypotheses = DeriveHypotheses(o.recipe, o.id, o.inputs, o.claims, earlier);
    if (!o.hypotheses.empty()) {
      const Verdict derived = o.verdict;
      o.verdict = VerdictGiven(derived, o.hypotheses);
      o.hypothesis = HypothesisSummary(o.hypotheses);
      if (o.verdict != derived) o.details["downgraded"] = DowngradeNote(derived, o.hypotheses);
    }
    earlier[o.id] = {o.verdict, o.inputs, o.claims, o.margin};
    result.obligations.push_back(std::move(o));
  };
  for (int k = 0; k < count; ++k) {
    if (tasks[static_cast<std::size_t>(k)].empty()) {
      result.groups_not_evaluated.push_back(GroupName(in.groups[static_cast<std::size_t>(k - 1)]));
      continue;
    }
    for (auto& o : tasks[static_cast<std::size_t>(k)]) push(std::move(o));
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.interrupted = InterruptRequested() || !result.groups_not_evaluated.empty();
  return result;
}

}  // namespace verification
}  // namespace auvform
