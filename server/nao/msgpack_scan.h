// Where one MessagePack value ends in a byte stream. LoLA sends bare MessagePack maps over a
// stream socket (no length prefix), so a reader must find each value's end before decoding it.
#pragma once

#include <cstddef>
#include <cstdint>

namespace safefall {

inline constexpr std::size_t kMsgpackIncomplete = 0;
inline constexpr std::size_t kMsgpackInvalid = static_cast<std::size_t>(-1);

// Size in bytes of the MessagePack value starting at data[0]: kMsgpackIncomplete when more bytes
// are needed, kMsgpackInvalid for a byte that starts no value (0xc1) or nesting deeper than 32.
std::size_t MsgpackValueSize(const std::uint8_t* data, std::size_t size);

}  // namespace safefall
