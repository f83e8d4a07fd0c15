#include "server/app/fall_map.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <set>
#include <sstream>

#include "controller/heading.h"

namespace safefall {
namespace {

long Key(double heading_deg) { return std::lround(heading_deg * 10.0); }

struct Accumulator {
  int trials = 0, fell = 0, hit = 0;
  double sum_cos = 0, sum_sin = 0;
};

// Colour wheel by push heading (hue = heading), for the SVG.
std::string HeadingColour(double heading_deg) {
  const double hue = std::fmod(heading_deg + 360.0, 360.0);
  char buf[32];
  std::snprintf(buf, sizeof buf, "hsl(%.0f,75%%,45%%)", hue);
  return buf;
}

// API heading → SVG point: 0° up, +90° right (clockwise from above).
void Polar(double cx, double cy, double r, double heading_deg, double* x, double* y) {
  const double a = heading_deg / kDegPerRad;
  *x = cx + r * std::sin(a);
  *y = cy - r * std::cos(a);
}

}  // namespace

const FallMapCell* FallMap::Cell(const std::string& strategy, double push_heading_deg) const {
  auto s = cells.find(strategy);
  if (s == cells.end()) return nullptr;
  auto c = s->second.find(Key(push_heading_deg));
  return c == s->second.end() ? nullptr : &c->second;
}

bool FallMapEntryFromJson(const nlohmann::json& line, FallMapEntry* out) {
  if (!line.is_object() || !line.contains("strategy") || !line.contains("push_heading_deg") ||
      !line.contains("fell") || !line["strategy"].is_string() ||
      !line["push_heading_deg"].is_number() || !line["fell"].is_boolean()) {
    return false;
  }
  FallMapEntry e;
  e.strategy = line["strategy"].get<std::string>();
  e.push_heading_deg = line["push_heading_deg"].get<double>();
  e.fell = line["fell"].get<bool>();
  if (e.fell) {
    if (!line.contains("fall_heading_deg") || !line["fall_heading_deg"].is_number()) return false;
    e.fall_heading_deg = line["fall_heading_deg"].get<double>();
  }
  if (line.contains("objects_hit") && line["objects_hit"].is_array()) {
    e.objects_hit = static_cast<int>(line["objects_hit"].size());
  }
  *out = e;
  return true;
}

FallMap BuildFallMap(const std::vector<FallMapEntry>& entries, double bin_deg) {
  FallMap map;
  std::map<std::string, std::map<long, Accumulator>> acc;
  std::set<long> headings;
  for (const FallMapEntry& e : entries) {
    if (std::find(map.strategies.begin(), map.strategies.end(), e.strategy) ==
        map.strategies.end()) {
      map.strategies.push_back(e.strategy);
    }
    const double binned = WrapAngle_deg(bin_deg * std::round(e.push_heading_deg / bin_deg));
    const long key = Key(binned == -180.0 ? 180.0 : binned);
    headings.insert(key);
    Accumulator& a = acc[e.strategy][key];
    ++a.trials;
    if (e.objects_hit > 0) ++a.hit;
    if (e.fell) {
      ++a.fell;
      a.sum_cos += std::cos(e.fall_heading_deg / kDegPerRad);
      a.sum_sin += std::sin(e.fall_heading_deg / kDegPerRad);
    }
  }
  for (long k : headings) map.push_headings_deg.push_back(static_cast<double>(k) / 10.0);
  for (auto& [strategy, by_heading] : acc) {
    for (auto& [key, a] : by_heading) {
      FallMapCell c;
      c.trials = a.trials;
      c.fell = a.fell;
      c.hit = a.hit;
      if (a.fell > 0) {
        c.mean_fall_heading_deg = std::atan2(a.sum_sin, a.sum_cos) * kDegPerRad;
        const double r = std::min(1.0, std::hypot(a.sum_cos, a.sum_sin) / a.fell);
        c.spread_deg = std::sqrt(-2.0 * std::log(std::max(r, 1e-12))) * kDegPerRad;
      }
      map.cells[strategy][key] = c;
    }
  }
  return map;
}

std::string FallMapTable(const FallMap& map) {
  std::ostringstream out;
  char buf[64];
  out << "fall heading [deg] (mean over trials that fell; '-' = survived, * = hit an object)\n";
  out << "push [deg]";
  for (const std::string& s : map.strategies) {
    std::snprintf(buf, sizeof buf, " %14s", s.c_str());
    out << buf;
  }
  out << '\n';
  for (double h : map.push_headings_deg) {
    std::snprintf(buf, sizeof buf, "%10.1f", h);
    out << buf;
    for (const std::string& s : map.strategies) {
      const FallMapCell* c = map.Cell(s, h);
      if (!c || c->fell == 0) {
        std::snprintf(buf, sizeof buf, " %14s", c ? "-" : "");
      } else {
        std::snprintf(buf, sizeof buf, " %13.1f%s", c->mean_fall_heading_deg, c->hit ? "*" : " ");
      }
      out << buf;
    }
    out << '\n';
  }
  return out.str();
}

nlohmann::json FallMapJson(const FallMap& map) {
  nlohmann::json j;
  j["strategies"] = map.strategies;
  j["push_headings_deg"] = map.push_headings_deg;
  nlohmann::json cells = nlohmann::json::array();
  for (const std::string& s : map.strategies) {
    for (double h : map.push_headings_deg) {
      const FallMapCell* c = map.Cell(s, h);
      if (!c) continue;
      nlohmann::json cell = {{"strategy", s},
                             {"push_heading_deg", h},
                             {"trials", c->trials},
                             {"fell", c->fell},
                             {"objects_hit", c->hit}};
      cell["mean_fall_heading_deg"] =
          c->fell ? nlohmann::json(c->mean_fall_heading_deg) : nlohmann::json(nullptr);
      cell["spread_deg"] = c->fell ? nlohmann::json(c->spread_deg) : nlohmann::json(nullptr);
      cells.push_back(cell);
    }
  }
  j["cells"] = cells;
  return j;
}

std::string FallMapSvg(const FallMap& map, const std::string& title) {
  const double size = 520, cx = 260, cy = 280;
  const int rings = static_cast<int>(map.strategies.size());
  const double outer = 200, inner = 50;
  const double step = rings > 0 ? (outer - inner) / std::max(1, rings) : 0;
  std::ostringstream svg;
  svg.precision(4);
  svg << std::fixed;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << size << "\" height=\"" << size + 20
      << "\" viewBox=\"0 0 " << size << ' ' << size + 20
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg << "<text x=\"" << cx << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" << title
      << "</text>\n";
  // Spokes every 45° with labels (API headings).
  for (int a = -135; a <= 180; a += 45) {
    double x, y, lx, ly;
    Polar(cx, cy, outer + 12, a, &x, &y);
    Polar(cx, cy, outer + 30, a, &lx, &ly);
    svg << "<line x1=\"" << cx << "\" y1=\"" << cy << "\" x2=\"" << x << "\" y2=\"" << y
        << "\" stroke=\"#ddd\"/>\n";
    svg << "<text x=\"" << lx << "\" y=\"" << ly + 4 << "\" text-anchor=\"middle\" fill=\"#555\">"
        << a << "°</text>\n";
  }
  // Outer ring: where each push points (the colour key).
  svg << "<circle cx=\"" << cx << "\" cy=\"" << cy << "\" r=\"" << outer + 12
      << "\" fill=\"none\" stroke=\"#bbb\"/>\n";
  for (double h : map.push_headings_deg) {
    double x, y;
    Polar(cx, cy, outer + 12, h, &x, &y);
    svg << "<path d=\"M" << x << ' ' << y << " l-5 -9 l10 0 z\" transform=\"rotate(" << h + 180
        << ' ' << x << ' ' << y << ")\" fill=\"" << HeadingColour(h) << "\"><title>push " << h
        << "°</title></path>\n";
  }
  for (int k = 0; k < rings; ++k) {
    const std::string& s = map.strategies[k];
    const double r = inner + step * (k + 0.5);
    svg << "<circle cx=\"" << cx << "\" cy=\"" << cy << "\" r=\"" << r
        << "\" fill=\"none\" stroke=\"#999\" stroke-dasharray=\"3 3\"/>\n";
    svg << "<text x=\"" << cx + 4 << "\" y=\"" << cy - r - 3 << "\" fill=\"#333\">" << s
        << "</text>\n";
    for (double h : map.push_headings_deg) {
      const FallMapCell* c = map.Cell(s, h);
      if (!c || c->fell == 0) continue;
      double x, y;
      Polar(cx, cy, r, c->mean_fall_heading_deg, &x, &y);
      svg << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"5\" fill=\"" << HeadingColour(h)
          << "\" stroke=\"" << (c->hit ? "black" : "white") << "\" stroke-width=\""
          << (c->hit ? 2 : 1) << "\"><title>" << s << ": push " << h << "° → fall "
          << c->mean_fall_heading_deg << "° (" << c->fell << "/" << c->trials
          << " fell)</title></circle>\n";
    }
  }
  svg << "<text x=\"8\" y=\"" << size + 12
      << "\" fill=\"#555\">Seen from above, 0° = robot forward (up), +90° = robot's right. "
         "Triangles: push headings; dots: mean fall heading per strategy ring, same colour; "
         "black ring = hit an object.</text>\n";
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace safefall
