#pragma once
// Every counter-based random stream of creepkit in one place (HOOMD's RNGIdentifiers idea): a stream id
// goes into the Philox counter together with the grain id and a draw index, so no two uses collide.
#include <cstdint>

namespace creepkit::core::rng_stream {

inline constexpr std::uint32_t kRsaPlacement = 0x52534101u;   ///< RSA: position + orientation attempts
inline constexpr std::uint32_t kRandomPacking = 0x52504b01u;  ///< compressed random test packings

}  // namespace creepkit::core::rng_stream
