#pragma once
// Shared by the rt_*_test.cpp files: sweep sizes that keep ThreadSanitizer/ASan runs short.

#include <cstddef>

namespace dartcatch::test {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__) || !defined(NDEBUG)
inline constexpr bool kSlowBuild = true;
#else
inline constexpr bool kSlowBuild = false;
#endif

/// `release` iterations in an optimised build, a tenth under sanitizers / Debug.
constexpr std::size_t iterations(std::size_t release) {
  return kSlowBuild ? release / 10 : release;
}

}  // namespace dartcatch::test
