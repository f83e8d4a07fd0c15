// Small helpers shared by the CLI subcommands: flag parsing with clear errors, reading files.
#pragma once

#include <cstdio>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace safefall::cli {

// Reads a whole file; nullopt (and a message on stderr naming the path) on failure.
std::optional<std::string> ReadFileOrComplain(const std::string& path, const char* command);

// `--name value` or `--name=value`: true if argv[*i] is that flag; stores the value and advances
// *i. Prints an error and sets *bad when the value is missing.
bool TakeValue(int argc, char** argv, int* i, std::string_view name, std::string* value, bool* bad,
               const char* command);

// Parses a number / integer for flag `name`; prints "<command>: --name must be …" on failure.
bool ParseDouble(const std::string& text, std::string_view name, double lo, double hi, double* out,
                 const char* command);
bool ParseInt(const std::string& text, std::string_view name, long lo, long hi, long* out,
              const char* command);

// Reads the JSON Lines shard files of a sharded run (`--merge`) into *by_index (one entry per
// index, in index order). Each non-empty line must be a JSON object with an integer "of" (the
// run's total, the same on every line) that `index_of` accepts, giving its index; otherwise the
// line is named on stderr ("<command>: F:N is not <line_kind> line" / "belongs to a different
// <run_kind>") and false is returned. *total receives "of" (-1 if no line).
bool ReadShardLines(const std::vector<std::string>& paths, const char* command,
                    const char* line_kind, const char* run_kind,
                    const std::function<bool(const nlohmann::json&, long*)>& index_of,
                    std::map<long, nlohmann::json>* by_index, long* total);

}  // namespace safefall::cli
