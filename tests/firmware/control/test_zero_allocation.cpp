// Zero heap use of the firmware core (issue 2, item 3): thousands of Controller::step() calls on a
// realistic sensor trajectory perform no allocation at all.
//
// Three independent witnesses:
//   1. this executable replaces the global operator new/new[]/delete/delete[] (all forms) with
//      counting versions;
//   2. it is linked with
//   -Wl,--wrap=malloc,calloc,realloc,free,aligned_alloc,posix_memalign,memalign,
//      so every C allocation from the firmware objects and the inlined Eigen code is counted;
//   3. under EIGEN_RUNTIME_NO_MALLOC (debug preset) Eigen itself asserts on any allocation while
//      set_is_malloc_allowed(false) is in force.
// Counting is switched on only around the measured calls, so Catch2's own allocations do not count.
#include <catch2/catch.hpp>
#include <cstddef>
#include <cstdlib>
#include <limits>
#include <new>

#include "control/controller.hpp"
#include "sensor_trajectory.hpp"

namespace {

struct AllocationCount {
  std::size_t operator_new = 0;  ///< calls of any global operator new / new[]
  std::size_t c_allocator =
      0;                     ///< malloc, calloc, realloc, aligned_alloc, posix_memalign, memalign
  std::size_t releases = 0;  ///< operator delete / delete[] and free (with a non-null pointer)
};

bool g_counting = false;
AllocationCount g_count;

void note_new() {
  if (g_counting) ++g_count.operator_new;
}
void note_c_alloc() {
  if (g_counting) ++g_count.c_allocator;
}
void note_release(const void* p) {
  if (g_counting && p != nullptr) ++g_count.releases;
}

enum class EigenCheck { kArmed, kOff };

/// Run `fn` with counting on (and, unless kOff, Eigen's allocation check armed); return what it
/// allocated.
template <typename Fn>
AllocationCount count_allocations(Fn&& fn, EigenCheck eigen = EigenCheck::kArmed) {
  g_count = AllocationCount{};
  g_counting = true;
#ifdef EIGEN_RUNTIME_NO_MALLOC
  Eigen::internal::set_is_malloc_allowed(eigen == EigenCheck::kOff);
#else
  static_cast<void>(eigen);
#endif
  fn();
#ifdef EIGEN_RUNTIME_NO_MALLOC
  Eigen::internal::set_is_malloc_allowed(true);
#endif
  g_counting = false;
  return g_count;
}

void* checked(void* p) {
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

}  // namespace

// ---- 2. the C allocator, wrapped at link time ---------------------------------------------------
// The linker's --wrap names __wrap_X and __real_X: reserved identifiers by necessity.
// NOLINTBEGIN(bugprone-reserved-identifier)
extern "C" {
void* __real_malloc(std::size_t size);
void* __real_calloc(std::size_t count, std::size_t size);
void* __real_realloc(void* p, std::size_t size);
void __real_free(void* p);
void* __real_aligned_alloc(std::size_t alignment, std::size_t size);
int __real_posix_memalign(void** p, std::size_t alignment, std::size_t size);
void* __real_memalign(std::size_t alignment, std::size_t size);

void* __wrap_malloc(std::size_t size) {
  note_c_alloc();
  return __real_malloc(size);
}
void* __wrap_calloc(std::size_t count, std::size_t size) {
  note_c_alloc();
  return __real_calloc(count, size);
}
void* __wrap_realloc(void* p, std::size_t size) {
  note_c_alloc();
  return __real_realloc(p, size);
}
void __wrap_free(void* p) {
  note_release(p);
  __real_free(p);
}
void* __wrap_aligned_alloc(std::size_t alignment, std::size_t size) {
  note_c_alloc();
  return __real_aligned_alloc(alignment, size);
}
int __wrap_posix_memalign(void** p, std::size_t alignment, std::size_t size) {
  note_c_alloc();
  return __real_posix_memalign(p, alignment, size);
}
void* __wrap_memalign(std::size_t alignment, std::size_t size) {
  note_c_alloc();
  return __real_memalign(alignment, size);
}
}  // extern "C"
// NOLINTEND(bugprone-reserved-identifier)

// ---- 1. the global operator new / delete, replaced --------------------------------------------
namespace {
std::size_t rounded_up(std::size_t size, std::size_t alignment) {
  const std::size_t n = size == 0 ? alignment : size;
  return (n + alignment - 1) / alignment * alignment;
}
void* aligned_new(std::size_t size, std::align_val_t alignment) {
  const auto a = static_cast<std::size_t>(alignment);
  return std::aligned_alloc(a, rounded_up(size, a));
}
}  // namespace

void* operator new(std::size_t size) {
  note_new();
  return checked(std::malloc(size == 0 ? 1 : size));
}
void* operator new[](std::size_t size) {
  note_new();
  return checked(std::malloc(size == 0 ? 1 : size));
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  note_new();
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  note_new();
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new(std::size_t size, std::align_val_t alignment) {
  note_new();
  return checked(aligned_new(size, alignment));
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
  note_new();
  return checked(aligned_new(size, alignment));
}
void* operator new(std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  note_new();
  return aligned_new(size, alignment);
}
void* operator new[](std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  note_new();
  return aligned_new(size, alignment);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  std::free(p);
}

// ---- the tests ----------------------------------------------------------------------------------
namespace {

using sftc::fw::Controller;
using sftc::fw::ControllerKind;
using sftc::fw::ControllerParams;
using sftc::fw::DerivativeSource;
using sftc::fw::Real;
using sftc::test::sample_time_us;
using sftc::test::sine_sensor_sample;

constexpr double kPeriod_s = 1e-3;
constexpr long kSteps = 10000;  // 10 s of 1 kHz control, ≥ 5000 as issue 2 asks
// Every kRejectEvery-th sample carries a NaN, so the input-rejection (reset) path runs too.
constexpr long kRejectEvery = 997;

ControllerParams params_for(ControllerKind kind, DerivativeSource source) {
  ControllerParams p;
  p.kind = kind;
  p.derivative_source = source;
  p.period_s = static_cast<Real>(kPeriod_s);
  return p;
}

/// kSteps periods of the sine trajectory, a NaN sample every kRejectEvery periods.
void run_trajectory(Controller& controller) {
  for (long k = 0; k < kSteps; ++k) {
    sftc::fw::SensorSample y = sine_sensor_sample(static_cast<double>(k) * kPeriod_s);
    if (k % kRejectEvery == kRejectEvery - 1) y.rate[0] = std::numeric_limits<Real>::quiet_NaN();
    controller.step(y, sample_time_us(k, kPeriod_s));
  }
}

AllocationCount allocations_of_run(const ControllerParams& params) {
  Controller controller(params);
  return count_allocations([&controller] {
    run_trajectory(controller);
    controller.reset();
  });
}

}  // namespace

// Property: the counters are live — a heap allocation inside the counting window is seen by both
// witnesses (otherwise the zero results below would prove nothing).
TEST_CASE("Allocation counters see operator new and malloc", "[zero_allocation]") {
  int* volatile from_new = nullptr;
  void* volatile from_malloc = nullptr;
  const AllocationCount seen = count_allocations([&] {
    from_new = new int(42);
    from_malloc = std::malloc(16);
  });
  delete from_new;
  std::free(from_malloc);
  CHECK(seen.operator_new == 1);
  CHECK(seen.c_allocator == 2);  // the malloc under operator new, and the direct one
}

// Property: the C-allocator wrap also sees Eigen's own (inlined) heap path, which is what a
// dynamic-size matrix in the firmware would take.
TEST_CASE("Allocation counters see an Eigen dynamic-size allocation", "[zero_allocation]") {
  constexpr Eigen::Index kSize = 64;
  volatile float sink = 0;
  const AllocationCount seen = count_allocations(
      [&sink] {
        const Eigen::VectorXf v = Eigen::VectorXf::Ones(kSize);
        sink = v.sum();
      },
      EigenCheck::kOff);
  CHECK(seen.c_allocator >= 1);
  CHECK(seen.releases >= 1);
  CHECK(sink == static_cast<float>(kSize));
}

// Property: constructing a controller of any kind allocates nothing.
TEST_CASE("Controller construction allocates nothing", "[zero_allocation]") {
  const ControllerKind kind =
      GENERATE(ControllerKind::kPassive, ControllerKind::kSmc, ControllerKind::kApidSmc);
  const ControllerParams params = params_for(kind, DerivativeSource::kLevant);
  const AllocationCount seen = count_allocations([&params] {
    const Controller controller(params);
    static_cast<void>(controller.output());
  });
  CHECK(seen.operator_new == 0);
  CHECK(seen.c_allocator == 0);
}

// Property: 10000 steps of the passive controller allocate nothing (both derivative sources).
TEST_CASE("Passive controller steps allocate nothing over 10000 periods", "[zero_allocation]") {
  const DerivativeSource source =
      GENERATE(DerivativeSource::kLevant, DerivativeSource::kBackwardDifference);
  const AllocationCount seen = allocations_of_run(params_for(ControllerKind::kPassive, source));
  CHECK(seen.operator_new == 0);
  CHECK(seen.c_allocator == 0);
  CHECK(seen.releases == 0);
}

// Property: 10000 steps of the SMC baseline allocate nothing (both derivative sources).
TEST_CASE("SMC controller steps allocate nothing over 10000 periods", "[zero_allocation]") {
  const DerivativeSource source =
      GENERATE(DerivativeSource::kLevant, DerivativeSource::kBackwardDifference);
  const AllocationCount seen = allocations_of_run(params_for(ControllerKind::kSmc, source));
  CHECK(seen.operator_new == 0);
  CHECK(seen.c_allocator == 0);
  CHECK(seen.releases == 0);
}

// Property: 10000 steps of the APID-SMC allocate nothing (both derivative sources).
TEST_CASE("APID-SMC controller steps allocate nothing over 10000 periods", "[zero_allocation]") {
  const DerivativeSource source =
      GENERATE(DerivativeSource::kLevant, DerivativeSource::kBackwardDifference);
  const AllocationCount seen = allocations_of_run(params_for(ControllerKind::kApidSmc, source));
  CHECK(seen.operator_new == 0);
  CHECK(seen.c_allocator == 0);
  CHECK(seen.releases == 0);
}

// Property: the fault-aware modes (ρ̂-weighted re-allocation, dead-corner following) allocate
// nothing either — the weighted W⁺ is inverted every period.
TEST_CASE("Fault-aware APID-SMC steps allocate nothing over 10000 periods", "[zero_allocation]") {
  const DerivativeSource source =
      GENERATE(DerivativeSource::kLevant, DerivativeSource::kBackwardDifference);
  ControllerParams params = params_for(ControllerKind::kApidSmc, source);
  params.faults.reallocate = true;
  params.faults.follow_dead_corner = true;
  const AllocationCount seen = allocations_of_run(params);
  CHECK(seen.operator_new == 0);
  CHECK(seen.c_allocator == 0);
  CHECK(seen.releases == 0);
}

// Property: the ride law (README "Ride control": skyhook, groundhook, strut-velocity estimate and
// load-flow feed-forward) allocates nothing either.
TEST_CASE("APID-SMC with the ride law steps allocate nothing over 10000 periods",
          "[zero_allocation]") {
  ControllerParams params =
      params_for(ControllerKind::kApidSmc, DerivativeSource::kBackwardDifference);
  params.ride.enabled = true;
  params.ride.groundhook_ns_per_m = sftc::fw::to_real(500.0);
  params.ride.load_flow_feedforward = sftc::fw::to_real(1.0);
  const AllocationCount seen = allocations_of_run(params);
  CHECK(seen.operator_new == 0);
  CHECK(seen.c_allocator == 0);
  CHECK(seen.releases == 0);
}

// Property: ρ̂ from the actuator model (filters, weighted least squares, a 4×4 LDLT every period)
// allocates nothing.
TEST_CASE("Actuator-model FDI steps allocate nothing over 10000 periods", "[zero_allocation]") {
  const sftc::fw::EffectivenessSource rho_source =
      GENERATE(sftc::fw::EffectivenessSource::kActuatorModel, sftc::fw::EffectivenessSource::kBoth);
  ControllerParams params =
      params_for(ControllerKind::kApidSmc, DerivativeSource::kBackwardDifference);
  params.faults.source = rho_source;
  const AllocationCount seen = allocations_of_run(params);
  CHECK(seen.operator_new == 0);
  CHECK(seen.c_allocator == 0);
  CHECK(seen.releases == 0);
}
