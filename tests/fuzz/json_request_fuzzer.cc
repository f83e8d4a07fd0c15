// libFuzzer harness: the JSON request parsers of the API (server/api/json_parse.cc) on arbitrary
// bytes, as HTTP bodies and as WebSocket messages. Every parser must either accept (and the
// result must encode without throwing) or refuse with an error that names a code; nothing may
// throw, crash or trip a sanitizer. Seed corpus: tests/fuzz/corpus/json_request/.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "server/api/json_codec.h"

using namespace safefall;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  ApiError error;
  WsRequest ws;
  if (ParseWsMessage(text, &ws, &error)) {
    // The same body through every op's parser, as the server's dispatch would.
    const nlohmann::json& body = ws.body;
    PushSpec push;
    if (ParsePush(body, &push, &error)) (void)DumpJson(ToJson(push));
    ControllerPatch patch;
    (void)ParseControllerPatch(body, &patch, &error);
    std::vector<ObjectSpec> objects;
    if (ParseObjects(body, &objects, &error)) (void)DumpJson(ObjectsToJson(objects));
    SimCommand sim;
    (void)ParseSimCommand(body, &sim, &error);
    Profile profile;
    if (ParseProfile(body, &profile, &error)) (void)DumpJson(ToJson(profile));
    TrialRequest trial;
    if (ParseTrialRequest(body, TrialRequest{}, &trial, &error)) (void)DumpJson(ToJson(trial));
    double rate_hz = 0;
    (void)ParseSubscribe(body, &rate_hz, &error);
    ResetRequest reset;
    (void)ParseReset(body, &reset, &error);
  } else if (error.code.empty()) {
    __builtin_trap();  // a refusal must say why
  }
  nlohmann::json j;
  if (!ParseJsonBody(text, &j, &error) && error.code.empty()) __builtin_trap();
  (void)ErrorBody(error);
  return 0;
}
