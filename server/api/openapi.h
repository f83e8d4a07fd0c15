// The OpenAPI 3.0 description of the API (served as GET /api/v1/openapi.json; docs/api.md is
// the prose version). A hand-written document kept next to the routes it describes.
#pragma once

#include <string_view>

namespace safefall {

std::string_view OpenApiJson();

}  // namespace safefall
