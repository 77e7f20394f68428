#pragma once
// The ECU's mode as ECU_STATUS carries it (STS_Mode of sil/protocol/suspension.dbc): a wire enum,
// so it lives with the codec; the app's link supervisor decides it.
#include <cstdint>

namespace sftc::protocol {

enum class EcuMode : std::uint8_t { kInit = 0, kActive = 1, kDegraded = 2, kSafe = 3 };

}  // namespace sftc::protocol
