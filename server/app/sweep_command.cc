// `safefall sweep` and `safefall sweep-merge`: parallel trial sweeps, JSON Lines results, and the
// fall-direction map (table, JSON, polar SVG).
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "server/api/json_codec.h"
#include "server/app/cli_util.h"
#include "server/app/commands.h"
#include "server/app/fall_map.h"
#include "server/common/build_paths.h"
#include "server/sim/sweep.h"

namespace safefall {
namespace {

constexpr const char* kSweep = "safefall sweep";
constexpr const char* kMerge = "safefall sweep-merge";

constexpr const char* kSweepUsage =
    "usage: safefall sweep [options]\n"
    "\n"
    "Runs push trials over headings x forces x durations x poses x strategies (a grid, or a\n"
    "seeded random sample) on worker threads; writes one JSON line per trial and the\n"
    "fall-direction map (measured fall heading per push heading for each strategy).\n"
    "\n"
    "  --headings LIST     push headings [deg]: '0,45,90' or 'start:stop:step' (stop excluded)\n"
    "                      (default -180:180:45)\n"
    "  --forces LIST       push forces [N] (default 20); with --random: the range min..max\n"
    "  --durations LIST    push durations [s] (default 0.3)\n"
    "  --poses LIST        stand, single_support_left, single_support_right (default stand)\n"
    "  --strategies LIST   none, lift_left, lift_right, step_left, step_right, auto; '+is' adds\n"
    "                      inertia shaping, e.g. 'none,lift_right,lift_right+is' (default none)\n"
    "  --target-heading D  desired fall heading [deg] for auto / inertia shaping\n"
    "  --objects JSON|@F   objects to avoid, as the body of PUT /api/v1/objects\n"
    "  --profile NAME      ideal (default) or nao_hardware\n"
    "  --release-on-trigger  end each push when the fall controller triggers (steady push)\n"
    "  --actuator          push with the linear actuator's rod instead of a force\n"
    "  --speeds LIST       rod speeds [m/s] with --actuator (default 0.1), in place of --forces\n"
    "  --stroke M          rod stroke [m] with --actuator (default 0.2)\n"
    "  --height M          push height above the floor [m] (default: the torso's CoM)\n"
    "  --max-time S        per-trial bound after the push [s] (default 3)\n"
    "  --random N          N random trials instead of the grid\n"
    "  --avoidance         the avoidance benchmark instead (see sweep --avoidance --help)\n"
    "  --seed S            base seed (default 1); trial i uses seed S + i\n"
    "  --threads N         worker threads (default: all cores)\n"
    "  --shard I/N         run only trials with index % N == I (for job arrays); merge the\n"
    "                      shards with `safefall sweep-merge`\n"
    "  --out FILE          JSON Lines results (default: sweep.jsonl)\n"
    "  --summary FILE      fall-direction map as JSON (default: <out>.summary.json)\n"
    "  --map FILE          fall-direction map as a polar SVG plot (default: <out>.map.svg)\n"
    "  --with-track        include each trial's CoM track in its line\n"
    "  --quiet             no progress bar\n"
    "  --model-dir DIR     directory with scene.xml and nao.xml\n"
    "  -h, --help          this help\n";

constexpr const char* kMergeUsage =
    "usage: safefall sweep-merge SHARD.jsonl... [--out FILE] [--summary FILE] [--map FILE]\n"
    "\n"
    "Joins the JSON Lines of a sharded sweep (ordered by trial index, duplicates dropped),\n"
    "reports missing trials, and writes the merged lines and the fall-direction map.\n"
    "\n"
    "  --out FILE      merged JSON Lines (default: merged.jsonl)\n"
    "  --summary FILE  map as JSON (default: <out>.summary.json)\n"
    "  --map FILE      map as SVG (default: <out>.map.svg)\n"
    "  -h, --help      this help\n";

std::vector<std::string> Split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

bool ParseNumberList(const std::string& text, const char* flag, double lo, double hi,
                     std::vector<double>* out) {
  std::vector<double> values;
  if (std::count(text.begin(), text.end(), ':') == 2) {
    const auto a = text.find(':'), b = text.find(':', a + 1);
    double start, stop, step;
    if (!cli::ParseDouble(text.substr(0, a), flag, lo, hi, &start, kSweep) ||
        !cli::ParseDouble(text.substr(a + 1, b - a - 1), flag, lo, hi + 360, &stop, kSweep) ||
        !cli::ParseDouble(text.substr(b + 1), flag, 1e-6, 1e6, &step, kSweep)) {
      return false;
    }
    for (double v = start; v < stop - 1e-9 && values.size() < 100000; v += step)
      values.push_back(v);
  } else {
    for (const std::string& item : Split(text)) {
      double v;
      if (!cli::ParseDouble(item, flag, lo, hi, &v, kSweep)) return false;
      values.push_back(v);
    }
  }
  if (values.empty()) {
    std::fprintf(stderr, "%s: %s needs at least one value\n", kSweep, flag);
    return false;
  }
  *out = values;
  return true;
}

std::string WithSuffix(const std::string& path, const char* suffix) {
  std::string base = path;
  if (base.size() > 6 && base.substr(base.size() - 6) == ".jsonl") base.resize(base.size() - 6);
  return base + suffix;
}

nlohmann::json SweepLine(const SweepOutcome& o, int total, bool with_track) {
  nlohmann::json j = o.ok ? (with_track ? ToJson(o.result) : TrialSummaryToJson(o.result))
                          : nlohmann::json::object();
  j.erase("id");
  j.erase("events");
  if (!with_track) j.erase("request");
  const TrialRequest& r = o.item.request;
  j["index"] = o.item.index;
  j["of"] = total;
  j["ok"] = o.ok;
  if (!o.ok) j["error"] = o.error;
  j["strategy"] = o.item.strategy;
  j["pose"] = r.pose;
  j["push_heading_deg"] = r.push.heading_deg;
  j["force_N"] = r.push.force_N;
  j["push_kind"] = r.push.kind;
  if (r.push.IsActuator()) j["speed_mps"] = r.push.speed_mps;
  j["duration_s"] = r.push.duration_s;
  j["seed"] = r.seed;
  if (!o.ok) j["fell"] = false;
  return j;
}

bool WriteMapFiles(const std::vector<FallMapEntry>& entries, const std::string& summary_path,
                   const std::string& map_path, const std::string& title, const char* cmd) {
  const FallMap map = BuildFallMap(entries);
  std::fputs(FallMapTable(map).c_str(), stdout);
  std::ofstream summary(summary_path);
  std::ofstream svg(map_path);
  if (!summary || !svg) {
    std::fprintf(stderr, "%s: cannot write %s / %s\n", cmd, summary_path.c_str(), map_path.c_str());
    return false;
  }
  summary << FallMapJson(map).dump(2) << '\n';
  svg << FallMapSvg(map, title);
  std::fprintf(stderr, "%s: wrote %s and %s\n", cmd, summary_path.c_str(), map_path.c_str());
  return true;
}

std::atomic<bool> g_cancel{false};
void OnSignal(int) { g_cancel = true; }

class ProgressBar {
 public:
  ProgressBar(std::size_t total, bool enabled)
      : total_(total), enabled_(enabled), start_(std::chrono::steady_clock::now()) {}
  void Update(std::size_t done, std::size_t fell) {
    if (!enabled_) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
    const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : 0.0;
    constexpr int kWidth = 30;
    const int filled = total_ ? static_cast<int>(kWidth * done / total_) : kWidth;
    std::fprintf(stderr, "\r[%-*s] %zu/%zu trials, %zu fell, %.1f trials/s, ETA %.0f s   ", kWidth,
                 std::string(filled, '#').c_str(), done, total_, fell, rate, eta);
    if (done == total_) std::fputc('\n', stderr);
  }

 private:
  std::size_t total_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

int RunSweepCommand(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::string_view(argv[i]) == "--avoidance") return RunAvoidanceCommand(argc, argv);
  }
  SweepSpec spec;
  spec.headings_deg.clear();
  for (int h = -180; h < 180; h += 45) spec.headings_deg.push_back(h);
  std::string out_path = "sweep.jsonl", summary_path, map_path, model_dir = DefaultModelDir();
  long threads = std::max(1u, std::thread::hardware_concurrency());
  long shard_index = 0, shard_count = 1;
  bool with_track = false, quiet = false, bad = false;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    std::string v;
    if (arg == "-h" || arg == "--help") {
      std::fputs(kSweepUsage, stdout);
      return 0;
    } else if (arg == "--release-on-trigger") {
      spec.release_on_trigger = true;
    } else if (arg == "--actuator") {
      spec.actuator = true;
    } else if (cli::TakeValue(argc, argv, &i, "--speeds", &v, &bad, kSweep)) {
      if (!bad && !ParseNumberList(v, "--speeds", 0.001, 2, &spec.speeds_mps)) return 2;
    } else if (cli::TakeValue(argc, argv, &i, "--stroke", &v, &bad, kSweep)) {
      if (bad || !cli::ParseDouble(v, "--stroke", 0.001, 0.5, &spec.stroke_m, kSweep)) return 2;
    } else if (cli::TakeValue(argc, argv, &i, "--height", &v, &bad, kSweep)) {
      double h;
      if (bad || !cli::ParseDouble(v, "--height", 0.01, 1, &h, kSweep)) return 2;
      spec.push_height_m = h;
    } else if (arg == "--with-track") {
      with_track = true;
    } else if (arg == "--quiet") {
      quiet = true;
    } else if (cli::TakeValue(argc, argv, &i, "--headings", &v, &bad, kSweep)) {
      if (!bad && !ParseNumberList(v, "--headings", -180, 180, &spec.headings_deg)) return 2;
    } else if (cli::TakeValue(argc, argv, &i, "--forces", &v, &bad, kSweep)) {
      if (!bad && !ParseNumberList(v, "--forces", 0, 500, &spec.forces_N)) return 2;
    } else if (cli::TakeValue(argc, argv, &i, "--durations", &v, &bad, kSweep)) {
      if (!bad && !ParseNumberList(v, "--durations", 0, 5, &spec.durations_s)) return 2;
    } else if (cli::TakeValue(argc, argv, &i, "--poses", &v, &bad, kSweep)) {
      if (bad) return 2;
      spec.poses = Split(v);
      for (const std::string& p : spec.poses) {
        if (std::find(kPoseNames.begin(), kPoseNames.end(), p) == kPoseNames.end()) {
          std::fprintf(stderr, "%s: unknown pose '%s'\n", kSweep, p.c_str());
          return 2;
        }
      }
      if (spec.poses.empty()) return 2;
    } else if (cli::TakeValue(argc, argv, &i, "--strategies", &v, &bad, kSweep)) {
      if (bad) return 2;
      spec.strategies.clear();
      for (const std::string& s : Split(v)) {
        SweepStrategy st;
        if (!SweepStrategy::Parse(s, &st)) {
          std::fprintf(stderr, "%s: unknown strategy '%s' (see --help)\n", kSweep, s.c_str());
          return 2;
        }
        spec.strategies.push_back(st);
      }
      if (spec.strategies.empty()) return 2;
    } else if (cli::TakeValue(argc, argv, &i, "--target-heading", &v, &bad, kSweep)) {
      double t;
      if (bad || !cli::ParseDouble(v, "--target-heading", -180, 180, &t, kSweep)) return 2;
      spec.target_heading_deg = t;
    } else if (cli::TakeValue(argc, argv, &i, "--objects", &v, &bad, kSweep)) {
      if (bad) return 2;
      if (!v.empty() && v[0] == '@') {
        auto text = cli::ReadFileOrComplain(v.substr(1), kSweep);
        if (!text) return 2;
        v = *text;
      }
      nlohmann::json body;
      ApiError error;
      if (!ParseJsonBody(v, &body, &error) || !ParseObjects(body, &spec.objects, &error)) {
        std::fprintf(stderr, "%s: --objects: %s\n", kSweep, error.message.c_str());
        return 2;
      }
    } else if (cli::TakeValue(argc, argv, &i, "--profile", &v, &bad, kSweep)) {
      if (bad || !Profile::FromName(v, spec.profile)) {
        std::fprintf(stderr, "%s: --profile must be ideal or nao_hardware\n", kSweep);
        return 2;
      }
    } else if (cli::TakeValue(argc, argv, &i, "--max-time", &v, &bad, kSweep)) {
      if (bad || !cli::ParseDouble(v, "--max-time", 0.1, 20, &spec.max_time_s, kSweep)) return 2;
    } else if (cli::TakeValue(argc, argv, &i, "--random", &v, &bad, kSweep)) {
      long n;
      if (bad || !cli::ParseInt(v, "--random", 1, 10000000, &n, kSweep)) return 2;
      spec.random_samples = static_cast<int>(n);
    } else if (cli::TakeValue(argc, argv, &i, "--seed", &v, &bad, kSweep)) {
      long s;
      if (bad || !cli::ParseInt(v, "--seed", 0, 1L << 52, &s, kSweep)) return 2;
      spec.seed = static_cast<std::uint64_t>(s);
    } else if (cli::TakeValue(argc, argv, &i, "--threads", &v, &bad, kSweep)) {
      if (bad || !cli::ParseInt(v, "--threads", 1, 256, &threads, kSweep)) return 2;
    } else if (cli::TakeValue(argc, argv, &i, "--shard", &v, &bad, kSweep)) {
      const auto slash = v.find('/');
      if (bad || slash == std::string::npos ||
          !cli::ParseInt(v.substr(slash + 1), "--shard N", 1, 1000000, &shard_count, kSweep) ||
          !cli::ParseInt(v.substr(0, slash), "--shard I", 0, shard_count - 1, &shard_index,
                         kSweep)) {
        std::fprintf(stderr, "%s: --shard must be I/N with 0 <= I < N\n", kSweep);
        return 2;
      }
    } else if (cli::TakeValue(argc, argv, &i, "--out", &out_path, &bad, kSweep) ||
               cli::TakeValue(argc, argv, &i, "--summary", &summary_path, &bad, kSweep) ||
               cli::TakeValue(argc, argv, &i, "--map", &map_path, &bad, kSweep) ||
               cli::TakeValue(argc, argv, &i, "--model-dir", &model_dir, &bad, kSweep)) {
      if (bad) return 2;
    } else {
      std::fprintf(stderr, "%s: unknown option '%s'\n\n%s", kSweep, argv[i], kSweepUsage);
      return 2;
    }
    if (bad) return 2;
  }
  if (summary_path.empty()) summary_path = WithSuffix(out_path, ".summary.json");
  if (map_path.empty()) map_path = WithSuffix(out_path, ".map.svg");

  const std::vector<SweepItem> all = PlanSweep(spec);
  const int total = static_cast<int>(all.size());
  const std::vector<SweepItem> items =
      PlanSweep(spec, static_cast<int>(shard_index), static_cast<int>(shard_count));
  std::ofstream out(out_path);
  if (!out) {
    std::fprintf(stderr, "%s: cannot write '%s'\n", kSweep, out_path.c_str());
    return 2;
  }
  std::fprintf(stderr, "%s: %zu trials (of %d) on %ld threads -> %s\n", kSweep, items.size(), total,
               threads, out_path.c_str());
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  ProgressBar bar(items.size(), !quiet && isatty(STDERR_FILENO));
  std::size_t done = 0, fell = 0, failed = 0;
  std::vector<FallMapEntry> entries;
  RunSweep(
      items, model_dir, static_cast<int>(threads),
      [&](const SweepOutcome& o) {
        const nlohmann::json line = SweepLine(o, total, with_track);
        out << DumpJson(line) << '\n';
        out.flush();  // a line per finished trial: an interrupted sweep keeps what it ran
        ++done;
        if (o.ok && o.result.fell) ++fell;
        if (!o.ok) {
          ++failed;
          std::fprintf(stderr, "\n%s: trial %d failed: %s\n", kSweep, o.item.index,
                       o.error.c_str());
        }
        FallMapEntry e;
        if (FallMapEntryFromJson(line, &e)) entries.push_back(e);
        bar.Update(done, fell);
      },
      &g_cancel);
  if (g_cancel) std::fprintf(stderr, "\n%s: interrupted after %zu trials\n", kSweep, done);
  std::fprintf(stderr, "%s: %zu trials, %zu fell, %zu failed\n", kSweep, done, fell, failed);
  if (!WriteMapFiles(entries, summary_path, map_path, "Fall-direction map", kSweep)) return 1;
  return failed == 0 && !g_cancel ? 0 : 1;
}

int RunSweepMergeCommand(int argc, char** argv) {
  std::vector<std::string> inputs;
  std::string out_path = "merged.jsonl", summary_path, map_path;
  bool bad = false;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::fputs(kMergeUsage, stdout);
      return 0;
    } else if (cli::TakeValue(argc, argv, &i, "--out", &out_path, &bad, kMerge) ||
               cli::TakeValue(argc, argv, &i, "--summary", &summary_path, &bad, kMerge) ||
               cli::TakeValue(argc, argv, &i, "--map", &map_path, &bad, kMerge)) {
      if (bad) return 2;
    } else if (!arg.empty() && arg[0] == '-') {
      std::fprintf(stderr, "%s: unknown option '%s'\n\n%s", kMerge, argv[i], kMergeUsage);
      return 2;
    } else {
      inputs.emplace_back(arg);
    }
  }
  if (inputs.empty()) {
    std::fprintf(stderr, "%s: no shard files given\n\n%s", kMerge, kMergeUsage);
    return 2;
  }
  if (summary_path.empty()) summary_path = WithSuffix(out_path, ".summary.json");
  if (map_path.empty()) map_path = WithSuffix(out_path, ".map.svg");
  std::map<long, nlohmann::json> by_index;
  long total = -1;
  const auto index_of = [](const nlohmann::json& j, long* index) {
    if (!j.contains("index") || !j["index"].is_number_integer()) return false;
    *index = j["index"].get<long>();
    return true;
  };
  if (!cli::ReadShardLines(inputs, kMerge, "a sweep", "sweep", index_of, &by_index, &total)) {
    return 2;
  }
  std::ofstream out(out_path);
  if (!out) {
    std::fprintf(stderr, "%s: cannot write '%s'\n", kMerge, out_path.c_str());
    return 2;
  }
  std::vector<FallMapEntry> entries;
  for (const auto& [index, j] : by_index) {
    out << DumpJson(j) << '\n';
    FallMapEntry e;
    if (FallMapEntryFromJson(j, &e)) entries.push_back(e);
  }
  const long missing = total - static_cast<long>(by_index.size());
  std::fprintf(stderr, "%s: %zu trials merged from %zu files into %s", kMerge, by_index.size(),
               inputs.size(), out_path.c_str());
  if (missing > 0) std::fprintf(stderr, "; %ld of %ld trials missing", missing, total);
  std::fputc('\n', stderr);
  if (!WriteMapFiles(entries, summary_path, map_path, "Fall-direction map", kMerge)) return 1;
  return missing > 0 ? 1 : 0;
}

}  // namespace safefall
