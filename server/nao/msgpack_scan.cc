#include "server/nao/msgpack_scan.h"

namespace safefall {
namespace {

constexpr int kMaxDepth = 32;

// Reads a big-endian unsigned of `n` bytes at data[pos]; false if not enough bytes.
bool ReadBe(const std::uint8_t* data, std::size_t size, std::size_t pos, int n, std::size_t* out) {
  if (pos + static_cast<std::size_t>(n) > size) return false;
  std::size_t v = 0;
  for (int i = 0; i < n; ++i) v = (v << 8) | data[pos + i];
  *out = v;
  return true;
}

// Advances *pos over one value. Returns 1 done, 0 incomplete, -1 invalid.
int Skip(const std::uint8_t* data, std::size_t size, std::size_t* pos, int depth) {
  if (depth > kMaxDepth) return -1;
  if (*pos >= size) return 0;
  const std::uint8_t b = data[(*pos)++];
  std::size_t len = 0;       // payload bytes to skip
  std::size_t children = 0;  // nested values to skip
  auto need = [&](int n, std::size_t* v) { return ReadBe(data, size, *pos, n, v); };
  if (b <= 0x7f || b >= 0xe0 || b == 0xc0 || b == 0xc2 || b == 0xc3) return 1;
  if ((b & 0xf0) == 0x80) {
    children = 2 * static_cast<std::size_t>(b & 0x0f);
  } else if ((b & 0xf0) == 0x90) {
    children = b & 0x0f;
  } else if ((b & 0xe0) == 0xa0) {
    len = b & 0x1f;
  } else {
    std::size_t n = 0;
    switch (b) {
      case 0xc4:
      case 0xd9:
        if (!need(1, &n)) return 0;
        *pos += 1;
        len = n;
        break;  // bin8/str8
      case 0xc5:
      case 0xda:
        if (!need(2, &n)) return 0;
        *pos += 2;
        len = n;
        break;
      case 0xc6:
      case 0xdb:
        if (!need(4, &n)) return 0;
        *pos += 4;
        len = n;
        break;
      case 0xc7:
        if (!need(1, &n)) return 0;
        *pos += 1;
        len = n + 1;
        break;  // ext8
      case 0xc8:
        if (!need(2, &n)) return 0;
        *pos += 2;
        len = n + 1;
        break;
      case 0xc9:
        if (!need(4, &n)) return 0;
        *pos += 4;
        len = n + 1;
        break;
      case 0xca:
        len = 4;
        break;  // float32
      case 0xcb:
        len = 8;
        break;  // float64
      case 0xcc:
      case 0xd0:
        len = 1;
        break;
      case 0xcd:
      case 0xd1:
        len = 2;
        break;
      case 0xce:
      case 0xd2:
        len = 4;
        break;
      case 0xcf:
      case 0xd3:
        len = 8;
        break;
      case 0xd4:
        len = 2;
        break;  // fixext
      case 0xd5:
        len = 3;
        break;
      case 0xd6:
        len = 5;
        break;
      case 0xd7:
        len = 9;
        break;
      case 0xd8:
        len = 17;
        break;
      case 0xdc:
        if (!need(2, &n)) return 0;
        *pos += 2;
        children = n;
        break;  // array16
      case 0xdd:
        if (!need(4, &n)) return 0;
        *pos += 4;
        children = n;
        break;  // array32
      case 0xde:
        if (!need(2, &n)) return 0;
        *pos += 2;
        children = 2 * n;
        break;  // map16
      case 0xdf:
        if (!need(4, &n)) return 0;
        *pos += 4;
        children = 2 * n;
        break;  // map32
      default:
        return -1;  // 0xc1: never used
    }
  }
  if (len > size - *pos) return 0;
  *pos += len;
  for (std::size_t i = 0; i < children; ++i) {
    const int r = Skip(data, size, pos, depth + 1);
    if (r != 1) return r;
  }
  return 1;
}

}  // namespace

std::size_t MsgpackValueSize(const std::uint8_t* data, std::size_t size) {
  std::size_t pos = 0;
  const int r = Skip(data, size, &pos, 0);
  if (r < 0) return kMsgpackInvalid;
  return r == 0 ? kMsgpackIncomplete : pos;
}

}  // namespace safefall
