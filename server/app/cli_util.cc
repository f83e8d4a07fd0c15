#include "server/app/cli_util.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace safefall::cli {

std::optional<std::string> ReadFileOrComplain(const std::string& path, const char* command) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "%s: cannot read '%s'\n", command, path.c_str());
    return std::nullopt;
  }
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool TakeValue(int argc, char** argv, int* i, std::string_view name, std::string* value, bool* bad,
               const char* command) {
  const std::string_view arg = argv[*i];
  if (arg == name) {
    if (*i + 1 >= argc) {
      std::fprintf(stderr, "%s: %.*s needs a value\n", command, static_cast<int>(name.size()),
                   name.data());
      *bad = true;
      return true;
    }
    *value = argv[++*i];
    return true;
  }
  if (arg.size() > name.size() + 1 && arg.substr(0, name.size()) == name &&
      arg[name.size()] == '=') {
    *value = std::string(arg.substr(name.size() + 1));
    return true;
  }
  return false;
}

bool ParseDouble(const std::string& text, std::string_view name, double lo, double hi, double* out,
                 const char* command) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno != 0 || !std::isfinite(v) || v < lo || v > hi) {
    std::fprintf(stderr, "%s: %.*s must be a number in [%g, %g], got '%s'\n", command,
                 static_cast<int>(name.size()), name.data(), lo, hi, text.c_str());
    return false;
  }
  *out = v;
  return true;
}

bool ParseInt(const std::string& text, std::string_view name, long lo, long hi, long* out,
              const char* command) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || v < lo || v > hi) {
    std::fprintf(stderr, "%s: %.*s must be an integer in [%ld, %ld], got '%s'\n", command,
                 static_cast<int>(name.size()), name.data(), lo, hi, text.c_str());
    return false;
  }
  *out = v;
  return true;
}

bool ReadShardLines(const std::vector<std::string>& paths, const char* command,
                    const char* line_kind, const char* run_kind,
                    const std::function<bool(const nlohmann::json&, long*)>& index_of,
                    std::map<long, nlohmann::json>* by_index, long* total) {
  *total = -1;
  for (const std::string& path : paths) {
    std::ifstream in(path);
    if (!in) {
      std::fprintf(stderr, "%s: cannot read '%s'\n", command, path.c_str());
      return false;
    }
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
      ++number;
      if (line.empty()) continue;
      nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
      long index = 0;
      if (j.is_discarded() || !j.is_object() || !j.contains("of") || !j["of"].is_number_integer() ||
          !index_of(j, &index)) {
        std::fprintf(stderr, "%s: %s:%d is not %s line\n", command, path.c_str(), number,
                     line_kind);
        return false;
      }
      if (*total >= 0 && j["of"].get<long>() != *total) {
        std::fprintf(stderr, "%s: %s:%d belongs to a different %s (of %ld, expected %ld)\n",
                     command, path.c_str(), number, run_kind, j["of"].get<long>(), *total);
        return false;
      }
      *total = j["of"].get<long>();
      by_index->emplace(index, std::move(j));
    }
  }
  return true;
}

}  // namespace safefall::cli
