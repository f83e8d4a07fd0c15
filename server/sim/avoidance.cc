#include "server/sim/avoidance.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>

#include "controller/heading.h"
#include "server/sim/simulation.h"

namespace safefall {
namespace {

constexpr const char* kFixedStrategies[][2] = {
    {"none", ""},         {"lift_left", ""},    {"lift_right", ""},   {"step_left", ""},
    {"step_right", ""},   {"none", "+is"},      {"lift_left", "+is"}, {"lift_right", "+is"},
    {"step_left", "+is"}, {"step_right", "+is"}};

double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, std::max(lo, hi))(rng);
}

// The case's own generator: depends on the seed and the index only (shard-independent).
std::mt19937_64 CaseRng(const AvoidanceSpec& spec, int index, std::uint64_t salt) {
  std::seed_seq seq{static_cast<std::uint32_t>(spec.seed),
                    static_cast<std::uint32_t>(spec.seed >> 32), static_cast<std::uint32_t>(index),
                    static_cast<std::uint32_t>(salt)};
  return std::mt19937_64(seq);
}

double SegmentDistance(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                       const Eigen::Vector2d& p) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

AvoidanceRun RunOne(Simulation& sim, const TrialRequest& base, const std::string& action,
                    const std::string& suffix, const AvoidanceSpec& spec,
                    const Eigen::Vector2d& origin, std::string* error) {
  TrialRequest req = base;
  AvoidanceRun run;
  run.strategy = action + suffix;
  (void)SupportActionFromName(action, req.controller.support_action);
  req.controller.inertia_shaping = !suffix.empty();
  TrialResult r;
  ApiError e;
  run.ok = RunTrialOn(sim, req, &r, &e);
  if (!run.ok) {
    *error = run.strategy + ": " + e.message;
    return run;
  }
  run.fell = r.fell;
  run.objects_hit = r.objects_hit;
  run.avoided = r.objects_hit.empty();
  run.triggered = r.trigger_time_s.has_value();
  run.fall_heading_deg = r.fall_heading_deg;
  run.predicted_heading_deg = r.predicted_heading_deg;
  run.action_used = r.support_action_used;
  run.shaping_used = r.shaping_used;
  const double h = r.fall_heading_deg.value_or(0.0);
  run.clearance_m = r.fall_heading_deg ? MeasuredClearance_m(spec, origin, h, req.objects) : 0.0;
  return run;
}

// 1–3 objects: the first on the uncontrolled fall's heading (± first_jitter_deg), the others
// within ± max_spread_deg of it; none overlapping another (a person next to a person, not inside).
std::vector<ObjectSpec> PlaceObjects(const AvoidanceSpec& spec, std::mt19937_64& rng,
                                     const Eigen::Vector2d& origin, double probe_heading_deg) {
  std::vector<ObjectSpec> objects;
  const int n = static_cast<int>(std::floor(Uniform(rng, spec.min_objects, spec.max_objects + 1)));
  for (int k = 0; k < std::clamp(n, spec.min_objects, spec.max_objects); ++k) {
    const double spread = k == 0 ? spec.first_jitter_deg : spec.max_spread_deg;
    const double h = probe_heading_deg + Uniform(rng, -spread, spread);
    const double dist = Uniform(rng, spec.min_distance_m, spec.max_distance_m);
    const Eigen::Vector2d p = origin + dist * DirectionFromHeadingDeg(h);
    ObjectSpec o;
    o.name = "obj" + std::to_string(k + 1);
    o.x_m = p.x();
    o.y_m = p.y();
    o.radius_m = Uniform(rng, spec.min_radius_m, spec.max_radius_m);
    o.height_m = spec.object_height_m;
    bool overlaps = false;
    for (const ObjectSpec& q : objects) {
      overlaps |= std::hypot(q.x_m - o.x_m, q.y_m - o.y_m) < q.radius_m + o.radius_m + 0.02;
    }
    if (!overlaps) objects.push_back(o);
  }
  return objects;
}

}  // namespace

const AvoidanceRun* AvoidanceCaseResult::Find(const std::string& strategy) const {
  for (const AvoidanceRun& r : runs) {
    if (r.strategy == strategy) return &r;
  }
  return nullptr;
}

double MeasuredClearance_m(const AvoidanceSpec& spec, const Eigen::Vector2d& p_W_origin,
                           double heading_deg, const std::vector<ObjectSpec>& objects) {
  const Eigen::Vector2d end =
      p_W_origin + spec.body_length_m * DirectionFromHeadingDeg(heading_deg);
  double best = 1e9;
  for (const ObjectSpec& o : objects) {
    const double d = SegmentDistance(p_W_origin, end, {o.x_m, o.y_m});
    best = std::min(best, d - o.radius_m - spec.body_half_width_m);
  }
  return best;
}

std::vector<AvoidanceCase> PlanAvoidance(const AvoidanceSpec& spec, int shard_index,
                                         int shard_count) {
  std::vector<AvoidanceCase> out;
  for (int i = 0; i < spec.cases; ++i) {
    if (shard_count > 1 && i % shard_count != shard_index) continue;
    std::mt19937_64 rng = CaseRng(spec, i, 1);
    AvoidanceCase c;
    c.index = i;
    TrialRequest& r = c.request;
    r.pose = "stand";
    r.push.heading_deg = Uniform(rng, -180.0, 180.0);
    r.push.force_N = Uniform(rng, spec.min_force_N, spec.max_force_N);
    r.push.height_m = Uniform(rng, spec.min_height_m, spec.max_height_m);
    r.push.duration_s = 1.5;
    r.push.release_on_trigger = true;
    r.profile = spec.profile;
    r.max_time_s = spec.max_time_s;
    r.seed = spec.seed + static_cast<std::uint64_t>(i);
    out.push_back(std::move(c));
  }
  return out;
}

AvoidanceCaseResult RunAvoidanceCase(Simulation& sim, const AvoidanceSpec& spec,
                                     const AvoidanceCase& c) {
  AvoidanceCaseResult out;
  out.c = c;
  TrialRequest probe = c.request;
  probe.controller.support_action = SupportAction::kNone;
  probe.controller.inertia_shaping = false;
  probe.objects.clear();
  TrialResult pr;
  ApiError e;
  if (!RunTrialOn(sim, probe, &pr, &e)) {
    out.error = "probe: " + e.message;
    return out;
  }
  out.ok = true;
  out.probe_fell = pr.fell && pr.fall_heading_deg.has_value();
  if (!out.probe_fell) return out;
  out.probe_heading_deg = pr.fall_heading_deg;
  out.probe_triggered = pr.trigger_time_s.has_value();
  const Eigen::Vector2d origin = pr.com_track.empty()
                                     ? Eigen::Vector2d(Eigen::Vector2d::Zero())
                                     : Eigen::Vector2d(pr.com_track.front().p_W_com.head<2>());
  // Objects the standing robot touches before its fall is detected are not in its fall path:
  // the trial ends at that touch with no trigger, every action is the same, and the case
  // measures nothing (seed 1: 10 of 83 falls in the first 100 cases; an arm reaches ≈ 0.2 m from
  // the rest CoM). Such a layout is drawn again from the case's generator, up to
  // kMaxLayoutDraws times; layouts that were valid at the first draw are unchanged.
  constexpr int kMaxLayoutDraws = 8;
  std::mt19937_64 rng = CaseRng(spec, c.index, 2);
  TrialRequest base = c.request;
  AvoidanceRun none;
  for (int draw = 0; draw < kMaxLayoutDraws; ++draw) {
    out.objects = PlaceObjects(spec, rng, origin, *out.probe_heading_deg);
    base.objects = out.objects;
    none = RunOne(sim, base, "none", "", spec, origin, &out.error);
    if (!none.ok) {
      out.ok = false;
      return out;
    }
    // A fall the detector misses even without objects (a real gap) keeps its first layout.
    out.layout_valid = !out.probe_triggered || none.triggered || none.objects_hit.empty();
    if (out.layout_valid) break;
    ++out.layout_redraws;
  }
  if (!out.layout_valid) return out;
  out.runs.push_back(none);
  out.avoidable = none.avoided;
  for (const auto& s : kFixedStrategies) {
    if (std::string(s[0]) == "none" && std::string(s[1]).empty()) continue;  // run above
    if (!spec.try_actions) continue;
    out.runs.push_back(RunOne(sim, base, s[0], s[1], spec, origin, &out.error));
    if (!out.runs.back().ok) {
      out.ok = false;
      return out;
    }
    out.avoidable |= out.runs.back().avoided;
  }
  out.runs.push_back(RunOne(sim, base, "auto", "", spec, origin, &out.error));
  if (!out.runs.back().ok) out.ok = false;
  return out;
}

void RunAvoidance(const std::vector<AvoidanceCase>& cases, const AvoidanceSpec& spec,
                  const std::string& model_dir, int threads,
                  const std::function<void(const AvoidanceCaseResult&)>& on_done,
                  const std::atomic<bool>* cancel) {
  std::atomic<std::size_t> next{0};
  std::mutex done_mutex;
  auto worker = [&]() {
    std::unique_ptr<Simulation> sim;
    std::string error;
    for (std::size_t i = next++; i < cases.size(); i = next++) {
      if (cancel && cancel->load()) return;
      AvoidanceCaseResult out;
      if (!sim) {
        SimulationOptions options;
        options.model_dir = model_dir;
        options.profile = spec.profile;
        sim = Simulation::Create(options, &error);
      }
      if (sim) {
        out = RunAvoidanceCase(*sim, spec, cases[i]);
      } else {
        out.c = cases[i];
        out.error = error;
      }
      std::lock_guard<std::mutex> lock(done_mutex);
      on_done(out);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::max(1, threads); ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
}

AvoidanceSummary SummarizeAvoidance(const std::vector<AvoidanceCaseResult>& results) {
  AvoidanceSummary s;
  double auto_clear = 0.0, none_clear = 0.0;
  for (const AvoidanceCaseResult& c : results) {
    ++s.cases;
    if (!c.ok) {
      ++s.failed;
      continue;
    }
    if (!c.probe_fell) {
      ++s.not_falls;
      continue;
    }
    s.layout_redraws += c.layout_redraws;
    if (!c.layout_valid) {
      ++s.no_layout;
      continue;
    }
    ++s.falls;
    s.never_triggered += !c.probe_triggered;
    const AvoidanceRun* a = c.Find("auto");
    const AvoidanceRun* none = c.Find("none");
    if (!a || !none) continue;
    s.auto_avoided_all += a->avoided;
    s.none_avoided_all += none->avoided;
    if (none->avoided && !a->avoided) ++s.auto_worse_than_none;
    if (c.avoidable) {
      ++s.avoidable;
      s.auto_avoided += a->avoided;
      s.none_avoided += none->avoided;
      auto_clear += a->clearance_m;
      none_clear += none->clearance_m;
    }
    for (const AvoidanceRun& r : c.runs) {
      if (!r.fell || !r.fall_heading_deg || !r.predicted_heading_deg) continue;
      const double err = HeadingDistanceDeg(*r.fall_heading_deg, *r.predicted_heading_deg);
      const bool step = r.action_used.rfind("step_", 0) == 0;
      const bool lift = r.action_used.rfind("lift_", 0) == 0;
      if (r.shaping_used) {
        s.shaping_errors_deg.push_back(err);
      } else if (step) {
        s.step_errors_deg.push_back(err);
      } else if (lift) {
        s.lift_errors_deg.push_back(err);
      }
      if (&r == a && step) {
        ++s.steps_taken;
        s.steps_within_15deg += err <= 15.0;
      }
    }
  }
  if (s.avoidable) {
    s.auto_mean_clearance_m = auto_clear / s.avoidable;
    s.none_mean_clearance_m = none_clear / s.avoidable;
  }
  return s;
}

std::string AvoidanceSvg(const AvoidanceSpec& spec, const std::vector<AvoidanceCaseResult>& results,
                         const AvoidanceSummary& summary, int max_panels) {
  constexpr int kPanel = 120, kCols = 10;
  constexpr double kScale = kPanel / 1.6;  // metres to pixels (±0.8 m)
  std::vector<const AvoidanceCaseResult*> shown;
  for (const AvoidanceCaseResult& c : results) {
    if (c.ok && c.probe_fell && static_cast<int>(shown.size()) < max_panels) shown.push_back(&c);
  }
  const int rows = std::max<int>(1, (static_cast<int>(shown.size()) + kCols - 1) / kCols);
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kCols * kPanel << "\" height=\""
      << rows * kPanel + 40 << "\" font-family=\"sans-serif\" font-size=\"10\">\n";
  char title[256];
  std::snprintf(title, sizeof title,
                "Avoidance: %d falls, %d avoidable; auto avoids %d (%.1f %%), no control %d "
                "(%.1f %%). Grey: no control, green/red: auto missed/hit, circles: objects",
                summary.falls, summary.avoidable, summary.auto_avoided, 100 * summary.AutoRate(),
                summary.none_avoided, 100 * summary.NoneRate());
  svg << "<text x=\"6\" y=\"16\" font-size=\"12\">" << title << "</text>\n";
  for (std::size_t i = 0; i < shown.size(); ++i) {
    const AvoidanceCaseResult& c = *shown[i];
    const double ox = (i % kCols) * kPanel + kPanel / 2.0;
    const double oy = 40 + (i / kCols) * kPanel + kPanel / 2.0;
    // API heading 0 = +x (forward) drawn up; +y (left) drawn left.
    auto px = [&](double x, double y) {
      return std::pair<double, double>(ox - y * kScale, oy - x * kScale);
    };
    svg << "<g><rect x=\"" << ox - kPanel / 2.0 + 1 << "\" y=\"" << oy - kPanel / 2.0 + 1
        << "\" width=\"" << kPanel - 2 << "\" height=\"" << kPanel - 2
        << "\" fill=\"none\" stroke=\"#ddd\"/>\n";
    svg << "<text x=\"" << ox - kPanel / 2.0 + 4 << "\" y=\"" << oy - kPanel / 2.0 + 12 << "\">#"
        << c.c.index << (c.avoidable ? "" : " (unavoidable)") << "</text>\n";
    for (const ObjectSpec& o : c.objects) {
      const auto [x, y] = px(o.x_m, o.y_m);
      svg << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"" << o.radius_m * kScale
          << "\" fill=\"#f0c040\" stroke=\"#a07000\"/>\n";
    }
    auto ray = [&](const std::optional<double>& h, const char* colour, double width) {
      if (!h) return;
      const Eigen::Vector2d d = spec.body_length_m * DirectionFromHeadingDeg(*h);
      const auto [x0, y0] = px(0, 0);
      const auto [x1, y1] = px(d.x(), d.y());
      svg << "<line x1=\"" << x0 << "\" y1=\"" << y0 << "\" x2=\"" << x1 << "\" y2=\"" << y1
          << "\" stroke=\"" << colour << "\" stroke-width=\"" << width
          << "\" stroke-linecap=\"round\"/>\n";
    };
    ray(c.probe_heading_deg, "#999", 3);
    if (const AvoidanceRun* a = c.Find("auto")) {
      ray(a->fall_heading_deg, a->avoided ? "#2a2" : "#d22", 2);
      svg << "<text x=\"" << ox - kPanel / 2.0 + 4 << "\" y=\"" << oy + kPanel / 2.0 - 5 << "\">"
          << a->action_used << (a->shaping_used ? "+is" : "") << "</text>\n";
    }
    svg << "</g>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace safefall
