#include "server/api/static_files.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <fstream>
#include <iterator>
#include <sstream>

namespace safefall {
namespace {

int Hex(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool IsWithin(const std::filesystem::path& root, const std::filesystem::path& p) {
  auto r = root.begin();
  auto q = p.begin();
  for (; r != root.end(); ++r, ++q) {
    if (q == p.end() || *r != *q) return false;
  }
  return true;
}

}  // namespace

bool PercentDecodePath(std::string_view in, std::string* out) {
  std::string s;
  s.reserve(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (in[i] != '%') {
      s.push_back(in[i]);
      continue;
    }
    if (i + 2 >= in.size() || Hex(in[i + 1]) < 0 || Hex(in[i + 2]) < 0) return false;
    s.push_back(static_cast<char>(Hex(in[i + 1]) * 16 + Hex(in[i + 2])));
    i += 2;
  }
  *out = std::move(s);
  return true;
}

std::string ContentTypeFor(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  struct Entry {
    const char* ext;
    const char* type;
  };
  static constexpr Entry kTypes[] = {
      {".html", "text/html; charset=utf-8"},
      {".htm", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".map", "application/json"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".jpg", "image/jpeg"},
      {".jpeg", "image/jpeg"},
      {".gif", "image/gif"},
      {".ico", "image/x-icon"},
      {".wasm", "application/wasm"},
      {".txt", "text/plain; charset=utf-8"},
      {".md", "text/markdown; charset=utf-8"},
      {".woff2", "font/woff2"},
      {".woff", "font/woff"},
      {".glb", "model/gltf-binary"},
      {".gltf", "model/gltf+json"},
      {".xml", "application/xml"},
  };
  for (const Entry& e : kTypes) {
    if (ext == e.ext) return e.type;
  }
  return "application/octet-stream";
}

bool ResolveStaticFile(const std::filesystem::path& web_root, std::string_view target_path,
                       StaticFile* out, ApiError* error) {
  const auto not_found = [&] {
    *error = ApiError{"not_found", "no such file", ""};
    return false;
  };
  std::string decoded;
  if (target_path.empty() || target_path.front() != '/' ||
      !PercentDecodePath(target_path, &decoded)) {
    *error = ApiError{"bad_request", "malformed path", ""};
    return false;
  }
  if (decoded.find('\0') != std::string::npos || decoded.find('\\') != std::string::npos) {
    *error = ApiError{"bad_request", "malformed path", ""};
    return false;
  }
  std::string relative;
  std::size_t start = 1;
  while (start <= decoded.size()) {
    std::size_t slash = decoded.find('/', start);
    if (slash == std::string::npos) slash = decoded.size();
    const std::string segment = decoded.substr(start, slash - start);
    if (!segment.empty()) {
      if (segment.front() == '.') return not_found();  // "..", ".", ".git", …
      if (!relative.empty()) relative += '/';
      relative += segment;
    }
    start = slash + 1;
  }
  if (relative.empty() || decoded.back() == '/') {
    relative += relative.empty() ? "index.html" : "/index.html";
  }
  std::error_code ec;
  const std::filesystem::path root = std::filesystem::canonical(web_root, ec);
  if (ec) return not_found();
  std::filesystem::path path = std::filesystem::canonical(root / relative, ec);
  if (ec || !IsWithin(root, path)) return not_found();
  if (std::filesystem::is_directory(path, ec)) {
    path = std::filesystem::canonical(path / "index.html", ec);
    if (ec || !IsWithin(root, path)) return not_found();
  }
  if (!std::filesystem::is_regular_file(path, ec)) return not_found();
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return not_found();
  const auto mtime = std::filesystem::last_write_time(path, ec);
  std::ostringstream etag;
  etag << '"' << std::hex << size << '-'
       << static_cast<unsigned long long>(mtime.time_since_epoch().count()) << '"';
  out->path = path;
  out->content_type = ContentTypeFor(path);
  out->etag = etag.str();
  out->size_bytes = size;
  return true;
}

bool ReadWholeFile(const std::filesystem::path& path, std::string* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  out->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return !in.bad();
}

}  // namespace safefall
