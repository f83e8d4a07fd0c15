// Static files of the browser viewer, served from the web root only (docs/api.md
// *Security*): percent-decoding, no path traversal (".." or "." segments, encoded or not,
// backslashes, NUL, hidden ".name" segments, symlinks leaving the root), index.html for
// directories, content types, and a validator (ETag) for `Cache-Control: no-cache` revalidation.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "server/api/json_codec.h"

namespace safefall {

struct StaticFile {
  std::filesystem::path path;  // canonical, inside the root
  std::string content_type;
  std::string etag;  // quoted, from size and modification time
  std::uintmax_t size_bytes = 0;
};

// Maps a request path ("/", "/src/app.js", "/a%20b.css") to a file under `web_root`. Returns
// false with a not_found or bad_request error.
[[nodiscard]] bool ResolveStaticFile(const std::filesystem::path& web_root,
                                     std::string_view target_path, StaticFile* out,
                                     ApiError* error);

// Content type by file extension (utf-8 for text types); application/octet-stream otherwise.
std::string ContentTypeFor(const std::filesystem::path& path);

// Percent-decodes a URL path; false on a malformed escape.
[[nodiscard]] bool PercentDecodePath(std::string_view in, std::string* out);

[[nodiscard]] bool ReadWholeFile(const std::filesystem::path& path, std::string* out);

}  // namespace safefall
