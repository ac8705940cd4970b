// Running, writing and merging campaigns (campaign/campaign.hpp).
#include "campaign/campaign.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/atomic_file.hpp"
#include "common/interrupt.hpp"
#include "run/budgeted_adversary.hpp"

namespace auvform {
namespace campaign {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

constexpr int kHistogramBins = 20;
constexpr int kWorst = 5;

std::string ManifestPath(const std::string& dir) { return dir + "/manifest.json"; }
std::string LogPath(const std::string& dir) { return dir + "/samples.jsonl"; }

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

CampaignManifest Manifest(const CampaignConfig& c, const Shard& shard) {
  return {c.name, c.display_path, c.hash, c.base.name, c.base.hash, c.samples, c.seed, shard.Text()};
}

/// DIR/manifest.json as written by Manifest; throws std::runtime_error for a file that is
/// not one (with the key at fault).
CampaignManifest ReadManifest(const std::string& dir) {
  try {
    return CampaignManifest::FromJson(json::parse(ReadAll(ManifestPath(dir))), ManifestPath(dir));
  } catch (const std::exception& e) {
    throw std::runtime_error(ManifestPath(dir) + ": not a campaign manifest (" + e.what() + ")");
  }
}


bool Exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

/// The results in DIR/samples.jsonl, by k. A torn last line (a run killed mid-write) is
/// dropped; a bad line elsewhere is an error (the file was edited).
std::map<int, SampleResult> ReadLog(const std::string& dir) {
  std::map<int, SampleResult> out;
  std::ifstream in(LogPath(dir));
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    try {
      const SampleResult r = SampleResult::FromJson(json::parse(lines[i]));
      out[r.k] = r;
    } catch (const std::exception& e) {
      if (i + 1 == lines.size()) break;  // torn last line
      throw std::runtime_error(LogPath(dir) + ":" + std::to_string(i + 1) + ": not a sample result (" + e.what() + ")");
    }
  }
  return out;
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (v[hi] - v[lo]) * (pos - static_cast<double>(lo));
}


/// Statistics and a 20-bin histogram over [min, max] of the finite values.
ValueSummary Summary(const std::vector<double>& all, const char* unit) {
  std::vector<double> v;
  for (double x : all) {
    if (std::isfinite(x)) v.push_back(x);
  }
  ValueSummary s;
  s.unit = unit;
  s.count = v.size();
  if (v.empty()) return s;
  const double lo = *std::min_element(v.begin(), v.end()), hi = *std::max_element(v.begin(), v.end());
  double sum = 0.0;
  for (double x : v) sum += x;
  s.min = lo;
  s.median = Quantile(v, 0.5);
  s.p95 = Quantile(v, 0.95);
  s.max = hi;
  s.mean = sum / static_cast<double>(v.size());
  std::vector<int> counts(kHistogramBins, 0);
  const double width = hi > lo ? (hi - lo) / kHistogramBins : 1.0;
  for (double x : v) {
    const int b = hi > lo ? std::min(kHistogramBins - 1, static_cast<int>((x - lo) / width)) : 0;
    counts[static_cast<std::size_t>(b)]++;
  }
  s.histogram = {lo, width, counts};
  return s;
}

std::string CsvNumber(double x) {
  if (!std::isfinite(x)) return "";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string CsvText(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

void WriteOutputs(const CampaignConfig& c, const std::vector<SampleResult>& samples, const Shard& shard,
                  const std::string& dir, bool partial, double wall, int ranks) {
  WriteFileAtomic(dir + "/samples.csv", SamplesCsv(c, samples));
  WriteFileAtomic(dir + "/campaign.json", CampaignJson(c, samples, shard, partial, wall, ranks).dump(2) + "\n");
}

}  // namespace

Shard ParseShard(const std::string& text) {
  const auto slash = text.find('/');
  Shard s;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("");
    std::size_t a = 0, b = 0;
    s.index = std::stoi(text.substr(0, slash), &a);
    s.count = std::stoi(text.substr(slash + 1), &b);
    if (a != slash || b != text.size() - slash - 1) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw std::invalid_argument("--shard: '" + text + "' — expected I/N with integers 0 <= I < N");
  }
  if (s.count < 1 || s.index < 0 || s.index >= s.count) {
    throw std::invalid_argument("--shard: '" + text + "' — expected I/N with integers 0 <= I < N");
  }
  return s;
}

Executor LocalExecutor(const CampaignConfig& config) {
  return [&config](const std::vector<int>& ks, const std::function<void(const SampleResult&)>& record) {
    for (int k : ks) record(RunSample(config, k));
  };
}

RunOutcome RunCampaign(const CampaignConfig& c, const RunSettings& s, const Executor& executor, int ranks) {
  const auto start = std::chrono::steady_clock::now();
  RunOutcome out;
  out.ranks = ranks;
  const std::string& dir = s.out_dir;
  EnsureWritableDirectory(dir);
  const CampaignManifest manifest = Manifest(c, s.shard);
  std::map<int, SampleResult> done;
  if (Exists(ManifestPath(dir))) {
    const CampaignManifest old = ReadManifest(dir);
    if (old.campaign_sha256 != c.hash || old.shard != s.shard.Text()) {
      throw std::runtime_error(dir + " holds another campaign or shard (" + old.campaign_file + ", shard " + old.shard +
                               "): use an empty --out directory");
    }
    if (!s.resume) {
      throw std::runtime_error(dir + " already holds this campaign's results: add --resume to continue it, or use an "
                               "empty --out directory");
    }
    done = ReadLog(dir);
  } else if (s.resume && Exists(LogPath(dir))) {
    throw std::runtime_error(LogPath(dir) + " exists without a manifest: not a campaign directory");
  }
  WriteFileAtomic(ManifestPath(dir), manifest.ToJson().dump(2) + "\n");
  // Rewrite the log from what is kept (dropping a torn last line), then append.
  {
    std::string kept;
    for (const auto& [k, r] : done) kept += r.ToJson().dump() + "\n";
    WriteFileAtomic(LogPath(dir), kept);
  }
  out.resumed = static_cast<int>(done.size());
  std::vector<int> todo;
  int total = 0;
  for (int k = 0; k < c.samples; ++k) {
    if (!s.shard.Owns(k)) continue;
    ++total;
    if (done.count(k) == 0) todo.push_back(k);
  }
  std::FILE* log = std::fopen(LogPath(dir).c_str(), "a");
  if (log == nullptr) throw std::runtime_error("cannot append to " + LogPath(dir));
  int finished = static_cast<int>(done.size());
  auto record = [&](const SampleResult& r) {
    const std::string line = r.ToJson().dump() + "\n";
    std::fwrite(line.data(), 1, line.size(), log);
    std::fflush(log);
    done[r.k] = r;
    ++finished;
    if (s.progress) s.progress(finished, total, r);
  };
  try {
    (executor ? executor : LocalExecutor(c))(todo, record);
  } catch (const Interrupted&) {
    out.interrupted = true;
  }
  std::fclose(log);
  for (auto& [k, r] : done) out.samples.push_back(r);
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  WriteOutputs(c, out.samples, s.shard, dir, out.interrupted || finished < total, out.wall_seconds, ranks);
  return out;
}

BudgetRefutationSummary SummarizeBudgetTest(const std::vector<SampleResult>& samples) {
  BudgetRefutationSummary b;
  for (const SampleResult& r : samples) {
    if (r.verdicts.count(check::LyapunovANN()) == 0 && !r.budget_refutation) continue;
    ++b.monitored;
    if (!r.budget_refutation) continue;
    if (b.refuting++ == 0) {
      b.first_k = r.k;
      b.first = *r.budget_refutation;
    }
  }
  return b;
}

CampaignSummary SummarizeCampaign(const CampaignConfig& c, const std::vector<SampleResult>& samples,
                                  const Shard& shard, bool partial, double wall, int ranks) {
  CampaignSummary out;
  out.manifest = Manifest(c, shard);
  out.analyses = c.analyses;
  for (const auto& v : c.vary) out.vary.push_back({v.field, v.distribution.Text(), v.unit, v.shared, v.vehicles.size()});
  out.partial = partial;
  int ok = 0;
  std::vector<double> late, tau[3], sat, jstar;
  int capped = 0;  // budgeted adversaries stopped by the wall-time cap
  for (const auto& r : samples) {
    ok += r.ok ? 1 : 0;
    late.push_back(r.late_error);
    for (int ch = 0; ch < 3; ++ch) tau[ch].push_back(r.peak_tau[ch]);
    sat.push_back(r.saturated_time);
    jstar.push_back(r.j_star);
    capped += StoppedByWallTimeCap(r.adversary_status) ? 1 : 0;
    for (const auto& [id, verdict] : r.verdicts) out.verdict_counts[id][verdict]++;
    for (const auto& [id, reason] : r.reasons) out.inconclusive_reasons.emplace(id, InconclusiveReason{r.k, reason});
    if (!r.ok) out.failures.push_back({r.k, r.error, RerunCommand(c, r.k)});
  }
  out.counts = {samples.size(), ok, static_cast<int>(samples.size()) - ok};
  out.late_error = Summary(late, "m");
  out.peak_tau_u = Summary(tau[0], "N");
  out.peak_tau_q = Summary(tau[1], "N*m");
  out.peak_tau_r = Summary(tau[2], "N*m");
  out.saturated_time = Summary(sat, "s");
  if (c.Has(Analysis::kLyapunov)) out.budget_test = SummarizeBudgetTest(samples);
  if (c.Has(Analysis::kAdversary)) {
    out.j_star = Summary(jstar, "m^2");
    out.adversary_search = AdversarySearchSummary{c.adversary_iterations, c.adversary_budget, capped};
  }
  // The base scenario's tightest limits: the lines of the report's torque histogram.
  Eigen::Vector3d lim = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  for (const auto& v : c.base.fleet) lim = lim.cwiseMin(v.limits.AsVector());
  if (!c.base.fleet.empty()) out.torque_limits = TorqueLimits{lim[0], lim[1], lim[2]};
  std::vector<const SampleResult*> order;
  for (const auto& r : samples) {
    if (std::isfinite(r.late_error)) order.push_back(&r);
  }
  std::stable_sort(order.begin(), order.end(),
                   [](const SampleResult* a, const SampleResult* b) { return a->late_error > b->late_error; });
  for (std::size_t i = 0; i < order.size() && i < static_cast<std::size_t>(kWorst); ++i) {
    out.worst_late_error.push_back({order[i]->k, order[i]->late_error, RerunCommand(c, order[i]->k)});
  }
  out.timing = {wall, ranks, wall > 0.0 ? static_cast<double>(samples.size()) / wall : 0.0};
  return out;
}

nlohmann::ordered_json CampaignJson(const CampaignConfig& c, const std::vector<SampleResult>& samples,
                                    const Shard& shard, bool partial, double wall, int ranks) {
  return SummarizeCampaign(c, samples, shard, partial, wall, ranks).ToJson();
}

std::string SamplesCsv(const CampaignConfig& c, const std::vector<SampleResult>& samples) {
  std::set<CheckId> verdict_names;
  for (const auto& r : samples) {
    for (const auto& [name, v] : r.verdicts) verdict_names.insert(name);
  }
  std::string h = "k,status,late_error[m],peak_tau_u[N],peak_tau_q[N*m],peak_tau_r[N*m],saturated_time[s]";
  if (c.Has(Analysis::kAdversary)) h += ",J_star[m^2],adversary_ipopt_status";
  const std::vector<std::string> names = c.ValueNames();
  for (const auto& n : names) h += "," + n;
  for (const auto& n : verdict_names) h += "," + n.Text();
  h += ",error\n";
  for (const auto& r : samples) {
    h += std::to_string(r.k) + "," + (r.ok ? "ok" : "failed") + "," + CsvNumber(r.late_error) + "," +
         CsvNumber(r.peak_tau[0]) + "," + CsvNumber(r.peak_tau[1]) + "," + CsvNumber(r.peak_tau[2]) + "," +
         CsvNumber(r.saturated_time);
    if (c.Has(Analysis::kAdversary)) {
      h += "," + CsvNumber(r.j_star) + "," + (r.adversary_status ? optim::StatusName(*r.adversary_status) : "");
    }
    for (std::size_t i = 0; i < names.size(); ++i) h += "," + (i < r.values.size() ? CsvNumber(r.values[i]) : "");
    for (const auto& n : verdict_names) {
      const auto it = r.verdicts.find(n);
      h += "," + (it == r.verdicts.end() ? std::string() : std::string(VerdictName(it->second)));
    }
    h += "," + (r.ok ? std::string() : CsvText(r.error)) + "\n";
  }
  return h;
}

void MergeShards(const CampaignConfig& c, const std::vector<std::string>& dirs, const std::string& out_dir) {
  if (dirs.empty()) throw std::runtime_error("campaign-merge: no shard directories given");
  int count = -1;
  std::map<int, std::string> seen;
  std::map<int, SampleResult> all;
  double wall = 0.0;
  for (const auto& dir : dirs) {
    if (!Exists(ManifestPath(dir))) throw std::runtime_error(dir + ": no manifest.json (not a campaign directory)");
    const CampaignManifest m = ReadManifest(dir);
    if (m.campaign_sha256 != c.hash) {
      throw std::runtime_error(dir + ": a shard of another campaign (" + m.campaign_file + ") or of another version of " +
                               c.display_path);
    }
    const Shard s = ParseShard(m.shard);
    if (count >= 0 && s.count != count) {
      throw std::runtime_error(dir + ": shard " + s.Text() + " does not split the campaign like the others (N = " +
                               std::to_string(count) + ")");
    }
    count = s.count;
    if (seen.count(s.index) != 0) {
      throw std::runtime_error(dir + ": shard " + s.Text() + " given twice (also " + seen[s.index] + ")");
    }
    seen[s.index] = dir;
    const std::map<int, SampleResult> part = ReadLog(dir);
    int expected = 0;
    for (int k = 0; k < c.samples; ++k) expected += s.Owns(k) ? 1 : 0;
    for (const auto& [k, r] : part) {
      if (!s.Owns(k)) throw std::runtime_error(dir + ": sample " + std::to_string(k) + " is not shard " + s.Text() + "'s");
      all[k] = r;
    }
    if (static_cast<int>(part.size()) != expected) {
      throw std::runtime_error(dir + ": shard " + s.Text() + " is incomplete: " + std::to_string(part.size()) + " of " +
                               std::to_string(expected) + " samples (finish it with --resume)");
    }
    try {
      wall = std::max(wall, CampaignTiming::FromJson(json::parse(ReadAll(dir + "/campaign.json"))).wall_seconds);
    } catch (const std::exception&) {
    }
  }
  for (int i = 0; i < count; ++i) {
    if (seen.count(i) == 0) {
      throw std::runtime_error("campaign-merge: shard " + std::to_string(i) + "/" + std::to_string(count) +
                               " is missing");
    }
  }
  EnsureWritableDirectory(out_dir);
  std::vector<SampleResult> samples;
  std::string log;
  for (const auto& [k, r] : all) {
    samples.push_back(r);
    log += r.ToJson().dump() + "\n";
  }
  const Shard whole;
  WriteFileAtomic(ManifestPath(out_dir), Manifest(c, whole).ToJson().dump(2) + "\n");
  WriteFileAtomic(LogPath(out_dir), log);
  WriteOutputs(c, samples, whole, out_dir, false, wall, count);
}

}  // namespace campaign
}  // namespace auvform
