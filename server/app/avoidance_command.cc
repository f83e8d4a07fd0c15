// `safefall sweep --avoidance`: the avoidance benchmark (server/sim/avoidance.h) — random falls
// with objects where the uncontrolled fall goes; JSON Lines per case, a summary (JSON and text)
// and the fall-direction map with the objects (SVG). Shards merge with `--merge`.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <map>
#include <thread>

#include "server/api/json_codec.h"
#include "server/app/cli_util.h"
#include "server/app/commands.h"
#include "server/common/build_paths.h"
#include "server/sim/avoidance.h"

namespace safefall {
namespace {

constexpr const char* kCmd = "safefall sweep --avoidance";

constexpr const char* kUsage =
    "usage: safefall sweep --avoidance [options]\n"
    "       safefall sweep --avoidance --merge SHARD.jsonl... [--out F] [--summary F] [--map F]\n"
    "\n"
    "Avoidance benchmark. Each case: a steady push (released at the trigger) from a random\n"
    "heading, force and height; the fall without control decides where 1-3 objects go (the first\n"
    "on that fall's path, 0.25-0.6 m away; a layout the standing robot touches before its fall\n"
    "is detected is drawn again). Every fixed action (none, lift_left, lift_right,\n"
    "step_left, step_right, each with and without inertia shaping) is tried with the objects: the\n"
    "case is avoidable if one of them hits nothing. Then auto runs. Reports the avoidable cases,\n"
    "auto's avoidance rate among them, the rate without control, mean clearance, prediction\n"
    "errors, and a fall-direction map (SVG). Seeded, deterministic, shardable.\n"
    "\n"
    "  --cases N          number of cases (default 20)\n"
    "  --seed S           base seed (default 1); a case depends only on S and its index\n"
    "  --profile NAME     ideal (default) or nao_hardware\n"
    "  --forces MIN,MAX   steady push force range [N] (default 10,24)\n"
    "  --heights MIN,MAX  push height range above the floor [m] (default 0.28,0.40)\n"
    "  --objects MIN,MAX  objects per case (default 1,3)\n"
    "  --distances MIN,MAX object distance from the robot [m] (default 0.25,0.6)\n"
    "  --no-actions       skip the fixed actions (avoidable unknown; none and auto only)\n"
    "  --threads N        worker threads (default: all cores)\n"
    "  --shard I/N        run only cases with index % N == I; join with --merge\n"
    "  --out FILE         JSON Lines, one case per line (default: avoidance.jsonl)\n"
    "  --summary FILE     summary JSON (default: <out>.summary.json)\n"
    "  --map FILE         fall-direction map with the objects, SVG (default: <out>.map.svg)\n"
    "  --min-rate R       exit 1 if auto's avoidance rate among avoidable cases is below R (0-1)\n"
    "  --model-dir DIR    directory with scene.xml and nao.xml\n"
    "  -h, --help         this help\n";

std::atomic<bool> g_cancel{false};
void OnSignal(int) { g_cancel = true; }

bool ParsePair(const std::string& v, const char* flag, double lo, double hi, double* a, double* b) {
  const auto comma = v.find(',');
  if (comma == std::string::npos) {
    std::fprintf(stderr, "%s: %s must be MIN,MAX\n", kCmd, flag);
    return false;
  }
  if (!cli::ParseDouble(v.substr(0, comma), flag, lo, hi, a, kCmd) ||
      !cli::ParseDouble(v.substr(comma + 1), flag, lo, hi, b, kCmd))
    return false;
  if (*a > *b) {
    std::fprintf(stderr, "%s: %s: MIN must not exceed MAX\n", kCmd, flag);
    return false;
  }
  return true;
}

nlohmann::json OptJson(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}
std::optional<double> OptFrom(const nlohmann::json& j) {
  if (!j.is_number()) return std::nullopt;
  return j.get<double>();
}

nlohmann::json CaseToJson(const AvoidanceCaseResult& c, int total) {
  nlohmann::json objects = nlohmann::json::array();
  for (const ObjectSpec& o : c.objects) {
    objects.push_back({{"name", o.name},
                       {"x_m", o.x_m},
                       {"y_m", o.y_m},
                       {"radius_m", o.radius_m},
                       {"height_m", o.height_m}});
  }
  nlohmann::json runs = nlohmann::json::array();
  for (const AvoidanceRun& r : c.runs) {
    runs.push_back({{"strategy", r.strategy},
                    {"fell", r.fell},
                    {"avoided", r.avoided},
                    {"triggered", r.triggered},
                    {"fall_heading_deg", OptJson(r.fall_heading_deg)},
                    {"predicted_heading_deg", OptJson(r.predicted_heading_deg)},
                    {"action_used", r.action_used},
                    {"shaping_used", r.shaping_used},
                    {"clearance_m", r.clearance_m},
                    {"objects_hit", r.objects_hit}});
  }
  const PushSpec& p = c.c.request.push;
  return {{"index", c.c.index},
          {"of", total},
          {"ok", c.ok},
          {"error", c.error},
          {"push_heading_deg", p.heading_deg},
          {"force_N", p.force_N},
          {"push_height_m", OptJson(p.height_m)},
          {"probe_fell", c.probe_fell},
          {"probe_heading_deg", OptJson(c.probe_heading_deg)},
          {"probe_triggered", c.probe_triggered},
          {"layout_redraws", c.layout_redraws},
          {"layout_valid", c.layout_valid},
          {"avoidable", c.avoidable},
          {"objects", std::move(objects)},
          {"runs", std::move(runs)}};
}

bool CaseFromJson(const nlohmann::json& j, AvoidanceCaseResult* c) {
  try {
    c->c.index = j.at("index").get<int>();
    c->ok = j.at("ok").get<bool>();
    c->error = j.value("error", "");
    c->c.request.push.heading_deg = j.at("push_heading_deg").get<double>();
    c->c.request.push.force_N = j.at("force_N").get<double>();
    c->c.request.push.height_m = OptFrom(j.at("push_height_m"));
    c->probe_fell = j.at("probe_fell").get<bool>();
    c->probe_heading_deg = OptFrom(j.at("probe_heading_deg"));
    c->probe_triggered = j.value("probe_triggered", true);  // files before layout redraws
    c->layout_redraws = j.value("layout_redraws", 0);
    c->layout_valid = j.value("layout_valid", true);
    c->avoidable = j.at("avoidable").get<bool>();
    for (const auto& o : j.at("objects")) {
      ObjectSpec s;
      s.name = o.at("name").get<std::string>();
      s.x_m = o.at("x_m").get<double>();
      s.y_m = o.at("y_m").get<double>();
      s.radius_m = o.at("radius_m").get<double>();
      s.height_m = o.at("height_m").get<double>();
      c->objects.push_back(s);
    }
    for (const auto& r : j.at("runs")) {
      AvoidanceRun a;
      a.ok = true;
      a.strategy = r.at("strategy").get<std::string>();
      a.fell = r.at("fell").get<bool>();
      a.avoided = r.at("avoided").get<bool>();
      a.triggered = r.value("triggered", false);
      a.fall_heading_deg = OptFrom(r.at("fall_heading_deg"));
      a.predicted_heading_deg = OptFrom(r.at("predicted_heading_deg"));
      a.action_used = r.at("action_used").get<std::string>();
      a.shaping_used = r.at("shaping_used").get<bool>();
      a.clearance_m = r.at("clearance_m").get<double>();
      a.objects_hit = r.at("objects_hit").get<std::vector<std::string>>();
      c->runs.push_back(std::move(a));
    }
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5))];
}

nlohmann::json ErrorsJson(const std::vector<double>& e, double within_deg) {
  const auto n_within =
      std::count_if(e.begin(), e.end(), [&](double x) { return x <= within_deg; });
  return {{"count", e.size()},
          {"median_deg", Percentile(e, 0.5)},
          {"p90_deg", Percentile(e, 0.9)},
          {"max_deg", e.empty() ? 0.0 : *std::max_element(e.begin(), e.end())},
          {"within_deg", within_deg},
          {"fraction_within", e.empty() ? 0.0 : double(n_within) / e.size()}};
}

nlohmann::json SummaryJson(const AvoidanceSummary& s) {
  return {{"cases", s.cases},
          {"failed", s.failed},
          {"not_falls", s.not_falls},
          {"no_layout", s.no_layout},
          {"layout_redraws", s.layout_redraws},
          {"falls", s.falls},
          {"never_triggered", s.never_triggered},
          {"avoidable", s.avoidable},
          {"auto_avoided", s.auto_avoided},
          {"auto_rate", s.AutoRate()},
          {"none_avoided", s.none_avoided},
          {"none_rate", s.NoneRate()},
          {"auto_avoided_of_all_falls", s.auto_avoided_all},
          {"none_avoided_of_all_falls", s.none_avoided_all},
          {"auto_worse_than_none", s.auto_worse_than_none},
          {"auto_mean_clearance_m", s.auto_mean_clearance_m},
          {"none_mean_clearance_m", s.none_mean_clearance_m},
          {"auto_steps", s.steps_taken},
          {"auto_steps_within_15deg", s.steps_within_15deg},
          {"step_prediction", ErrorsJson(s.step_errors_deg, 15.0)},
          {"lift_prediction", ErrorsJson(s.lift_errors_deg, 15.0)},
          {"shaping_prediction", ErrorsJson(s.shaping_errors_deg, 15.0)}};
}

void PrintSummary(const AvoidanceSummary& s) {
  std::printf("cases %d: %d falls (%d did not fall, %d failed), %d avoidable\n", s.cases, s.falls,
              s.not_falls, s.failed, s.avoidable);
  std::printf(
      "layouts drawn again (the standing robot touched an object): %d; cases left "
      "without a layout: %d; falls the detector never saw: %d\n",
      s.layout_redraws, s.no_layout, s.never_triggered);
  std::printf("avoidable cases: auto avoided %d (%.1f %%), no control %d (%.1f %%)\n",
              s.auto_avoided, 100 * s.AutoRate(), s.none_avoided, 100 * s.NoneRate());
  std::printf("all falls: auto avoided %d, no control %d; auto worse than no control: %d\n",
              s.auto_avoided_all, s.none_avoided_all, s.auto_worse_than_none);
  std::printf("mean clearance (avoidable): auto %.3f m, no control %.3f m\n",
              s.auto_mean_clearance_m, s.none_mean_clearance_m);
  std::printf("auto steps: %d, within 15 deg of prediction: %d\n", s.steps_taken,
              s.steps_within_15deg);
  for (const auto& [name, e] :
       {std::pair<const char*, const std::vector<double>*>{"step", &s.step_errors_deg},
        {"lift", &s.lift_errors_deg},
        {"shaping", &s.shaping_errors_deg}}) {
    std::printf("%s prediction |pred - meas|: n %zu, median %.1f, p90 %.1f deg\n", name, e->size(),
                Percentile(*e, 0.5), Percentile(*e, 0.9));
  }
}

int WriteOutputs(const AvoidanceSpec& spec, std::vector<AvoidanceCaseResult>& results,
                 const std::string& summary_path, const std::string& map_path, double min_rate) {
  std::sort(results.begin(), results.end(),
            [](const auto& a, const auto& b) { return a.c.index < b.c.index; });
  const AvoidanceSummary summary = SummarizeAvoidance(results);
  PrintSummary(summary);
  std::ofstream js(summary_path), svg(map_path);
  if (!js || !svg) {
    std::fprintf(stderr, "%s: cannot write %s / %s\n", kCmd, summary_path.c_str(),
                 map_path.c_str());
    return 2;
  }
  js << SummaryJson(summary).dump(2) << '\n';
  svg << AvoidanceSvg(spec, results, summary);
  std::fprintf(stderr, "%s: wrote %s and %s\n", kCmd, summary_path.c_str(), map_path.c_str());
  if (summary.failed > 0) return 1;
  if (min_rate > 0 && summary.AutoRate() < min_rate) {
    std::fprintf(stderr, "%s: auto's avoidance rate %.3f is below --min-rate %.3f\n", kCmd,
                 summary.AutoRate(), min_rate);
    return 1;
  }
  return 0;
}

std::string WithSuffix(const std::string& path, const char* suffix) {
  std::string base = path;
  if (base.size() > 6 && base.substr(base.size() - 6) == ".jsonl") base.resize(base.size() - 6);
  return base + suffix;
}

}  // namespace

int RunAvoidanceCommand(int argc, char** argv) {
  AvoidanceSpec spec;
  std::string out_path = "avoidance.jsonl", summary_path, map_path, model_dir = DefaultModelDir();
  long threads = std::max(1u, std::thread::hardware_concurrency());
  long shard_index = 0, shard_count = 1;
  bool bad = false, merge = false;
  double min_rate = 0.0;
  std::vector<std::string> inputs;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    std::string v;
    if (arg == "-h" || arg == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (arg == "--avoidance") {
      continue;
    } else if (arg == "--merge") {
      merge = true;
    } else if (arg == "--no-actions") {
      spec.try_actions = false;
    } else if (cli::TakeValue(argc, argv, &i, "--cases", &v, &bad, kCmd)) {
      long n;
      if (bad || !cli::ParseInt(v, "--cases", 1, 1000000, &n, kCmd)) return 2;
      spec.cases = static_cast<int>(n);
    } else if (cli::TakeValue(argc, argv, &i, "--seed", &v, &bad, kCmd)) {
      long s;
      if (bad || !cli::ParseInt(v, "--seed", 0, 1L << 52, &s, kCmd)) return 2;
      spec.seed = static_cast<std::uint64_t>(s);
    } else if (cli::TakeValue(argc, argv, &i, "--profile", &v, &bad, kCmd)) {
      if (bad || !Profile::FromName(v, spec.profile)) {
        std::fprintf(stderr, "%s: --profile must be ideal or nao_hardware\n", kCmd);
        return 2;
      }
    } else if (cli::TakeValue(argc, argv, &i, "--forces", &v, &bad, kCmd)) {
      if (bad || !ParsePair(v, "--forces", 0.1, 500, &spec.min_force_N, &spec.max_force_N))
        return 2;
    } else if (cli::TakeValue(argc, argv, &i, "--heights", &v, &bad, kCmd)) {
      if (bad || !ParsePair(v, "--heights", 0.05, 0.6, &spec.min_height_m, &spec.max_height_m))
        return 2;
    } else if (cli::TakeValue(argc, argv, &i, "--objects", &v, &bad, kCmd)) {
      double a, b;
      if (bad || !ParsePair(v, "--objects", 1, 3, &a, &b)) return 2;
      spec.min_objects = static_cast<int>(a);
      spec.max_objects = static_cast<int>(b);
    } else if (cli::TakeValue(argc, argv, &i, "--distances", &v, &bad, kCmd)) {
      if (bad || !ParsePair(v, "--distances", 0.2, 1.0, &spec.min_distance_m, &spec.max_distance_m))
        return 2;
    } else if (cli::TakeValue(argc, argv, &i, "--threads", &v, &bad, kCmd)) {
      if (bad || !cli::ParseInt(v, "--threads", 1, 256, &threads, kCmd)) return 2;
    } else if (cli::TakeValue(argc, argv, &i, "--min-rate", &v, &bad, kCmd)) {
      if (bad || !cli::ParseDouble(v, "--min-rate", 0, 1, &min_rate, kCmd)) return 2;
    } else if (cli::TakeValue(argc, argv, &i, "--shard", &v, &bad, kCmd)) {
      const auto slash = v.find('/');
      if (bad || slash == std::string::npos ||
          !cli::ParseInt(v.substr(slash + 1), "--shard N", 1, 1000000, &shard_count, kCmd) ||
          !cli::ParseInt(v.substr(0, slash), "--shard I", 0, shard_count - 1, &shard_index, kCmd)) {
        std::fprintf(stderr, "%s: --shard must be I/N with 0 <= I < N\n", kCmd);
        return 2;
      }
    } else if (cli::TakeValue(argc, argv, &i, "--out", &out_path, &bad, kCmd) ||
               cli::TakeValue(argc, argv, &i, "--summary", &summary_path, &bad, kCmd) ||
               cli::TakeValue(argc, argv, &i, "--map", &map_path, &bad, kCmd) ||
               cli::TakeValue(argc, argv, &i, "--model-dir", &model_dir, &bad, kCmd)) {
      if (bad) return 2;
    } else if (merge && !arg.empty() && arg[0] != '-') {
      inputs.emplace_back(arg);
    } else {
      std::fprintf(stderr, "%s: unknown option '%s'\n\n%s", kCmd, argv[i], kUsage);
      return 2;
    }
    if (bad) return 2;
  }
  if (summary_path.empty()) summary_path = WithSuffix(out_path, ".summary.json");
  if (map_path.empty()) map_path = WithSuffix(out_path, ".map.svg");
  std::vector<AvoidanceCaseResult> results;
  if (merge) {
    if (inputs.empty()) {
      std::fprintf(stderr, "%s: --merge needs shard files\n", kCmd);
      return 2;
    }
    std::map<long, nlohmann::json> by_index;
    long total = -1;
    const auto index_of = [](const nlohmann::json& j, long* index) {
      AvoidanceCaseResult c;
      if (!CaseFromJson(j, &c)) return false;
      *index = c.c.index;
      return true;
    };
    if (!cli::ReadShardLines(inputs, kCmd, "an avoidance", "benchmark", index_of, &by_index,
                             &total)) {
      return 2;
    }
    std::ofstream out(out_path);
    if (!out) {
      std::fprintf(stderr, "%s: cannot write '%s'\n", kCmd, out_path.c_str());
      return 2;
    }
    for (const auto& [index, j] : by_index) {
      out << j.dump() << '\n';
      AvoidanceCaseResult c;
      (void)CaseFromJson(j, &c);
      results.push_back(std::move(c));
    }
    const long missing = total - static_cast<long>(by_index.size());
    if (missing > 0) std::fprintf(stderr, "%s: %ld of %ld cases missing\n", kCmd, missing, total);
    const int rc = WriteOutputs(spec, results, summary_path, map_path, min_rate);
    return missing > 0 ? 1 : rc;
  }
  const std::vector<AvoidanceCase> cases =
      PlanAvoidance(spec, static_cast<int>(shard_index), static_cast<int>(shard_count));
  std::ofstream out(out_path);
  if (!out) {
    std::fprintf(stderr, "%s: cannot write '%s'\n", kCmd, out_path.c_str());
    return 2;
  }
  std::fprintf(stderr, "%s: %zu cases (of %d) on %ld threads -> %s\n", kCmd, cases.size(),
               spec.cases, threads, out_path.c_str());
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const bool tty = isatty(STDERR_FILENO);
  RunAvoidance(
      cases, spec, model_dir, static_cast<int>(threads),
      [&](const AvoidanceCaseResult& c) {
        out << CaseToJson(c, spec.cases).dump() << '\n';
        out.flush();  // an interrupted run keeps every finished case
        if (!c.ok)
          std::fprintf(stderr, "\n%s: case %d failed: %s\n", kCmd, c.c.index, c.error.c_str());
        results.push_back(c);
        if (tty) std::fprintf(stderr, "\r%zu/%zu cases   ", results.size(), cases.size());
      },
      &g_cancel);
  if (tty) std::fputc('\n', stderr);
  if (g_cancel) std::fprintf(stderr, "%s: interrupted after %zu cases\n", kCmd, results.size());
  const int rc = WriteOutputs(spec, results, summary_path, map_path, min_rate);
  return g_cancel ? 1 : rc;
}

}  // namespace safefall
