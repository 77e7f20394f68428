#pragma once
// A DBC file read at run time, for decoding any log (sftc-replay decode --dbc): messages (BO_),
// their signals (SG_: start|length@order sign (scale,offset) [min|max] "unit" receivers), value
// tables (VAL_), float signals (SIG_VALTYPE_) and the VFrameFormat attribute (CAN FD). Every other
// DBC statement (VERSION, NS_, BS_, BU_, CM_, BA_DEF_, BA_, ...) is read and ignored, since it
// does not change a decoded value. Simple multiplexing is decoded: a signal marked M is the
// multiplexer, one marked mN is in the frame only when the multiplexer's raw value is N
// (DbcMessage::carries). Extended multiplexing (mNM, SG_MUL_VAL_, two M signals) is refused with an
// error naming it. Checked against
// tests/firmware/protocol/dbc_reader.py by tests/replay.
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

namespace sftc::sil {

enum class DbcValueType : std::uint8_t { kInteger, kFloat32, kFloat64 };

struct DbcSignal {
  std::string name;
  unsigned start_bit = 0;     ///< DBC start bit: LSB for @1 (Intel), MSB for @0 (Motorola)
  unsigned length = 0;        ///< [bit], 1..64
  bool little_endian = true;  ///< @1
  bool is_signed = false;     ///< '-'
  double scale = 1.0, offset = 0.0, min = 0.0, max = 0.0;
  std::string unit;
  std::vector<std::string> receivers;
  DbcValueType value_type = DbcValueType::kInteger;
  std::map<std::int64_t, std::string> choices;  ///< VAL_
  bool multiplexer = false;  ///< M: its raw value says which mN signals the frame carries
  bool multiplexed = false;  ///< mN: present only when the multiplexer's raw value is N
  std::uint64_t multiplex_value = 0;
};

struct DbcMessage {
  std::uint32_t id = 0;  ///< without the DBC's extended flag (bit 31)
  bool extended = false;
  std::string name;
  unsigned length = 0;  ///< [byte]
  std::string sender;
  bool fd = false;  ///< VFrameFormat StandardCAN_FD / ExtendedCAN_FD
  std::vector<DbcSignal> signals;
  std::size_t line = 0;  ///< of its BO_, for messages
  /// The multiplexer (M) signal, nullptr when the message is not multiplexed.
  const DbcSignal* multiplexer() const;
  /// Whether the frame `data` carries signal `s`: always, unless s is mN and the multiplexer's raw
  /// value is not N.
  bool carries(const DbcSignal& s, const std::uint8_t* data, std::size_t size) const;
};

struct Dbc {
  std::vector<DbcMessage> messages;   ///< in file order
  std::vector<std::string> warnings;  ///< "FILE:LINE: what" for statements ignored (dangling VAL_)
  const DbcMessage* find(std::uint32_t id, bool extended) const;
};

/// Parses DBC text. Empty string on success, else "FILE:LINE: what".
std::string parse_dbc(std::istream& in, const std::string& file_name, Dbc& out);
std::string read_dbc_file(const std::string& path, Dbc& out);

/// The signal's raw value (sign-extended when signed; IEEE bits for float signals) from a payload
/// of `size` bytes; the caller makes sure the signal fits (size >= its message's length).
std::uint64_t dbc_raw_bits(const DbcSignal& signal, const std::uint8_t* data, std::size_t size);
/// Physical value: raw · scale + offset (float signals: the IEEE value · scale + offset).
double dbc_physical(const DbcSignal& signal, const std::uint8_t* data, std::size_t size);

}  // namespace sftc::sil
