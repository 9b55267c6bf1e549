// SWARM_ASAN is defined when the tests are built with AddressSanitizer
// (scripts/test.sh --sanitize): ASan owns malloc then, so tests that count
// or measure glibc's allocations take another path.
#pragma once

#if defined(__SANITIZE_ADDRESS__)
#define SWARM_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SWARM_ASAN 1
#endif
#endif
