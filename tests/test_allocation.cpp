// Env::step must not allocate once the first reset is done.
#include <catch2/catch.hpp>
#include <atomic>
#include <cstdlib>
#include <new>

#include "core/rng.hpp"
#include "sim/env.hpp"
#include "sanitizer.hpp"

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace

#ifdef SWARM_ASAN
// Under AddressSanitizer (scripts/test.sh --sanitize) ASan owns malloc and
// operator new: replacing them would bypass its allocator (and crash in its
// start-up, before its shadow memory exists, so that the binary listed no
// tests). Count through the sanitizer's allocation hook instead, which sees
// malloc and operator new alike. (Part of the sanitizer allocator interface;
// GCC ships no header for it.)
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void on_malloc(const volatile void*, std::size_t) {
  if (counting) ++allocations;
}
void on_free(const volatile void*) {}
const int hooks_installed = __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
}  // namespace
#else
// Eigen allocates with malloc, not operator new: count both (glibc's
// __libc_malloc is the real allocator behind our malloc).
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* malloc(std::size_t size) {
  if (counting) ++allocations;
  return __libc_malloc(size);
}

void* operator new(std::size_t size) {
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif

TEST_CASE("Env::step allocates nothing after the first reset", "[env][allocation]") {
#ifdef SWARM_ASAN
  REQUIRE(hooks_installed != 0);
#endif
  // The counter sees both kinds of allocation.
  counting = true;
  { std::vector<int> by_new(100); }
  // volatile: GCC may drop a malloc whose block is only freed (it does at -O2
  // when malloc is not replaced, as under the sanitizers).
  void* volatile by_malloc = std::malloc(64);
  counting = false;
  std::free(by_malloc);
  REQUIRE(allocations == 2);
  allocations = 0;

  for (const char* downlink : {"gated", "ideal"}) {
    auto s = swarm::core::parse_scenario("zones: {count: 6, radius: 6}\n", "alloc.yaml", {std::string("comms.downlink=") + downlink});
    swarm::sim::Env env(s);
    swarm::core::Rng rng(1);
    std::vector<int> actions(3);
    long steps = 0;
    for (std::uint64_t seed = 0; seed < 5; ++seed) {
      env.reset(seed);
      while (!env.done()) {
        for (auto& a : actions) a = static_cast<int>(rng.below(5));
        counting = true;
        env.step(actions);
        counting = false;
        ++steps;
      }
    }
    INFO("downlink " << downlink);
    REQUIRE(steps > 1000);
    REQUIRE(env.metrics().records_synced > 0);  // the buffer and sync paths ran
    REQUIRE(allocations == 0);
  }
}
