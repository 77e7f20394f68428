#include <catch2/catch.hpp>

#include "hal/can_frame.hpp"

using sftc::hal::CanFrame;
using sftc::hal::dlc_to_len;
using sftc::hal::frame_is_valid;
using sftc::hal::frame_len_is_valid;
using sftc::hal::len_to_dlc;

TEST_CASE("CAN dlc maps to the ISO 11898-1 lengths and back") {
  // Property: dlc_to_len is the standard table and len_to_dlc inverts it on every valid length.
  constexpr std::uint8_t kLengths[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  for (std::uint8_t dlc = 0; dlc < 16; ++dlc) {
    CHECK(dlc_to_len(dlc) == kLengths[dlc]);
    CHECK(len_to_dlc(kLengths[dlc]) == dlc);
  }
}

TEST_CASE("CAN len_to_dlc rounds an FD length up to the next DLC") {
  // Property: a length between two DLC lengths needs the larger one (the driver pads).
  CHECK(len_to_dlc(9) == 9);
  CHECK(len_to_dlc(13) == 10);
  CHECK(len_to_dlc(33) == 14);
  CHECK(len_to_dlc(200) == 15);
}

TEST_CASE("CAN frame lengths valid for classic are 0..8, for FD only the DLC lengths") {
  // Property: classic frames carry at most 8 bytes; FD frames only lengths a DLC can encode.
  CHECK(frame_len_is_valid(8, false));
  CHECK_FALSE(frame_len_is_valid(9, false));
  CHECK(frame_len_is_valid(12, true));
  CHECK_FALSE(frame_len_is_valid(13, true));
  CHECK(frame_len_is_valid(64, true));
  CHECK_FALSE(frame_len_is_valid(65, true));
}

TEST_CASE("CAN frame validity rejects out-of-range ids and BRS without FD") {
  // Property: an 11-bit id stops at 0x7FF, a 29-bit id at 0x1FFFFFFF; BRS needs FD.
  CanFrame frame;
  frame.id = 0x7FF;
  CHECK(frame_is_valid(frame));
  frame.id = 0x800;
  CHECK_FALSE(frame_is_valid(frame));
  frame.extended = true;
  CHECK(frame_is_valid(frame));
  frame.id = 0x20000000;
  CHECK_FALSE(frame_is_valid(frame));
  frame.id = 0x100;
  frame.brs = true;
  CHECK_FALSE(frame_is_valid(frame));
  frame.fd = true;
  CHECK(frame_is_valid(frame));
}
