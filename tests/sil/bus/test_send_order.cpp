// The bus recorder's send order (SendOrder): frames come as the kernel delivers them and are
// written as they were sent.
#include <catch2/catch.hpp>
#include <cstdint>
#include <vector>

#include "bus/send_order.hpp"

using namespace sftc;

namespace {

hal::CanFrame sent_at(std::uint32_t id, std::uint64_t t_us) {
  hal::CanFrame f;
  f.id = id;
  f.timestamp_us = t_us;
  return f;
}

struct Written {
  std::vector<std::uint32_t> ids;
  std::vector<std::uint64_t> times_us;
  void operator()(const hal::CanFrame& f) {
    ids.push_back(f.id);
    times_us.push_back(f.timestamp_us);
  }
};

}  // namespace

TEST_CASE("The recorder writes frames in send order once the window has passed them",
          "[bus][recorder]") {
  // Property: frames that arrive out of send order are written oldest first (one send time: in
  // arrival order), and only once now − window has passed their send time; the rest stay held.
  sil::SendOrder order(50);
  Written w;
  const auto write = [&w](const hal::CanFrame& f) { w(f); };
  order.add(sent_at(2, 1010));  // an answer that overtook what it answers
  order.add(sent_at(1, 1000));
  order.add(sent_at(3, 1010));
  order.add(sent_at(4, 1100));
  order.release(1059, write);
  CHECK(w.ids == std::vector<std::uint32_t>{1});
  order.release(1060, write);
  CHECK(w.ids == std::vector<std::uint32_t>{1, 2, 3});
  CHECK(w.times_us == std::vector<std::uint64_t>{1000, 1010, 1010});
  CHECK(order.held() == 1);
  order.release(1149, write);
  CHECK(order.held() == 1);
  order.release_all(write);
  CHECK(w.ids == std::vector<std::uint32_t>{1, 2, 3, 4});
  CHECK(order.late() == 0);
}

TEST_CASE("A frame older than one already written keeps the log's times from going back",
          "[bus][recorder]") {
  // Property: a frame whose send time precedes the last written one (its sender stalled past
  // the window) is written next, at that last time, and counted as late.
  sil::SendOrder order(50);
  Written w;
  const auto write = [&w](const hal::CanFrame& f) { w(f); };
  order.add(sent_at(1, 1000));
  order.release(2000, write);
  order.add(sent_at(2, 900));
  order.add(sent_at(3, 1001));
  order.release_all(write);
  CHECK(w.ids == std::vector<std::uint32_t>{1, 2, 3});
  CHECK(w.times_us == std::vector<std::uint64_t>{1000, 1000, 1001});
  CHECK(order.late() == 1);
}
