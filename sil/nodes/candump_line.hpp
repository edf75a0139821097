// One line of a candump log (`candump -l` / `candump -L`): "(sec.usec) IFACE ID#DATA",
// "ID#R" for a remote frame, "ID##FDATA" for CAN FD (F = flags nibble, bit 0 BRS).
// 3 hex digits of ID = an 11-bit frame (at most 7FF), 8 = a 29-bit frame (at most 1FFFFFFF). The reader of canlog_decode,
// in a unit of its own so that tests and the fuzz harness link it without a main.
#pragma once

#include "firmware/protocol/can_frame.hpp"

namespace sil {

/// Maximum timestamp accepted [s]: candump writes Unix times (~1.8e9 s); beyond 1e12 s a
/// stamp is not a recording's time, and the microsecond cast of the caller stays far below
/// 2^64 (1.8e13 s).
inline constexpr double kCandumpMaxTimestampS = 1e12;

/// Parses one NUL-terminated line. True when it is a frame: `t_s` in [0, 1e12], `frame`
/// with id, extended, fd, bit_rate_switch, length and data set (length <= 8 classic, a
/// valid CAN FD length for FD), `remote` set for a remote frame (then nothing but the id
/// and extended flag is meaningful). False for anything else (the outputs then hold
/// whatever was read so far and must not be used).
bool parse_candump_line(const char* line, double& t_s, fc::protocol::CanAnyFrame& frame, bool& remote);

}  // namespace sil
