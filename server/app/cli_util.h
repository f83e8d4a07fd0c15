// Small helpers shared by the CLI subcommands: flag parsing with clear errors, reading files.
#pragma once

#include <cstdio>
#include <optional>
#include <string>
#include <string_view>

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

}  // namespace safefall::cli
