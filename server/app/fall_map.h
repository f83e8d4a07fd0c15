// The fall-direction map of a sweep: for each strategy, the measured fall heading per push
// heading (circular mean over the trials that fell), as a text table, JSON and a polar SVG plot.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace safefall {

struct FallMapEntry {
  std::string strategy;
  double push_heading_deg = 0.0;
  bool fell = false;
  double fall_heading_deg = 0.0;  // valid iff fell
  int objects_hit = 0;
};

struct FallMapCell {
  int trials = 0;
  int fell = 0;
  int hit = 0;                         // trials that hit an object
  double mean_fall_heading_deg = 0.0;  // circular mean over the trials that fell
  double spread_deg = 0.0;             // circular standard deviation
};

struct FallMap {
  std::vector<std::string> strategies;    // in first-seen order
  std::vector<double> push_headings_deg;  // sorted
  // cells[strategy][push heading, rounded to 0.1°]
  std::map<std::string, std::map<long, FallMapCell>> cells;
  const FallMapCell* Cell(const std::string& strategy, double push_heading_deg) const;
};

// Push headings are grouped to the nearest `bin_deg` (random sweeps have continuous headings).
FallMap BuildFallMap(const std::vector<FallMapEntry>& entries, double bin_deg = 1.0);
// Reads one sweep JSON line (as written by `safefall sweep`) into an entry; false if malformed.
bool FallMapEntryFromJson(const nlohmann::json& line, FallMapEntry* out);

std::string FallMapTable(const FallMap& map);
nlohmann::json FallMapJson(const FallMap& map);
// Polar plot: one ring per strategy; on each ring a dot per push heading at the angle of the mean
// fall heading, coloured by the push heading (the outer ring shows the push headings).
// 0° (forward) points up, +90° (the robot's right) to the right, as seen from above.
std::string FallMapSvg(const FallMap& map, const std::string& title);

}  // namespace safefall
