#include "server/sim/sweep.h"

#include <algorithm>
#include <mutex>
#include <random>
#include <thread>

#include "server/sim/simulation.h"

namespace safefall {

std::string SweepStrategy::Name() const {
  return std::string(SupportActionName(action)) + (inertia_shaping ? "+is" : "");
}

bool SweepStrategy::Parse(const std::string& text, SweepStrategy* out) {
  SweepStrategy s;
  std::string name = text;
  constexpr std::string_view kSuffix = "+is";
  if (name.size() > kSuffix.size() && name.substr(name.size() - kSuffix.size()) == kSuffix) {
    s.inertia_shaping = true;
    name.resize(name.size() - kSuffix.size());
  }
  if (!SupportActionFromName(name, s.action)) return false;
  *out = s;
  return true;
}

namespace {

SweepItem MakeItem(const SweepSpec& spec, int index, double heading, double force, double duration,
                   const std::string& pose, const SweepStrategy& strategy) {
  SweepItem item;
  item.index = index;
  item.strategy = strategy.Name();
  TrialRequest& r = item.request;
  r.pose = pose;
  r.push.heading_deg = heading;
  r.push.force_N = force;
  r.push.duration_s = duration;
  r.push.release_on_trigger = spec.release_on_trigger;
  r.push.height_m = spec.push_height_m;
  if (spec.actuator) {  // `force` is the rod's speed here (PlanSweep)
    r.push.kind = "actuator";
    r.push.force_N = 0.0;
    r.push.speed_mps = force;
    r.push.stroke_m = spec.stroke_m;
  }
  r.controller.support_action = strategy.action;
  r.controller.inertia_shaping = strategy.inertia_shaping;
  r.controller.target_heading_deg = spec.target_heading_deg;
  r.objects = spec.objects;
  r.profile = spec.profile;
  r.seed = spec.seed + static_cast<std::uint64_t>(index);
  r.max_time_s = spec.max_time_s;
  return item;
}

}  // namespace

std::vector<SweepItem> PlanSweep(const SweepSpec& spec, int shard_index, int shard_count) {
  std::vector<SweepItem> all;
  const std::vector<double>& magnitudes = spec.actuator ? spec.speeds_mps : spec.forces_N;
  if (spec.random_samples > 0) {
    std::mt19937_64 rng(spec.seed);
    const auto [fmin, fmax] = std::minmax_element(magnitudes.begin(), magnitudes.end());
    std::uniform_real_distribution<double> heading(-180.0, 180.0), force(*fmin, *fmax);
    auto pick = [&rng](std::size_t n) {
      return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
    };
    for (int i = 0; i < spec.random_samples; ++i) {
      const double h = heading(rng), f = force(rng);
      const double d = spec.durations_s[pick(spec.durations_s.size())];
      const std::string& pose = spec.poses[pick(spec.poses.size())];
      const SweepStrategy& s = spec.strategies[pick(spec.strategies.size())];
      all.push_back(MakeItem(spec, i, h, f, d, pose, s));
    }
  } else {
    int index = 0;
    for (const std::string& pose : spec.poses)
      for (const SweepStrategy& s : spec.strategies)
        for (double f : magnitudes)
          for (double d : spec.durations_s)
            for (double h : spec.headings_deg)
              all.push_back(MakeItem(spec, index++, h, f, d, pose, s));
  }
  if (shard_count <= 1) return all;
  std::vector<SweepItem> shard;
  for (SweepItem& item : all) {
    if (item.index % shard_count == shard_index) shard.push_back(std::move(item));
  }
  return shard;
}

void RunSweep(const std::vector<SweepItem>& items, const std::string& model_dir, int threads,
              const std::function<void(const SweepOutcome&)>& on_done,
              const std::atomic<bool>* cancel) {
  std::atomic<std::size_t> next{0};
  std::mutex done_mutex;
  auto worker = [&]() {
    std::unique_ptr<Simulation> sim;
    for (std::size_t i = next++; i < items.size(); i = next++) {
      if (cancel && cancel->load()) return;
      SweepOutcome out;
      out.item = items[i];
      ApiError error;
      if (!sim) {
        SimulationOptions options;
        options.model_dir = model_dir;
        options.profile = out.item.request.profile;
        options.objects = out.item.request.objects;
        sim = Simulation::Create(options, &out.error);
      }
      if (sim) {
        out.ok = RunTrialOn(*sim, out.item.request, &out.result, &error);
        if (!out.ok) out.error = error.message;
        out.result.source = "sweep";
      }
      std::lock_guard<std::mutex> lock(done_mutex);
      on_done(out);
    }
  };
  const int n = std::max(1, threads);
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
}

}  // namespace safefall
