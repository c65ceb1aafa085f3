// SPDX-License-Identifier: BSD-3-Clause
// Whether the tests run in a sanitizer build, for the tests that scale their case counts down
// there so that the sanitized CI stage stays within its budget.
#pragma once

namespace gvdtg::test {

/// True in an ASan/UBSan/TSan build: the property tests then run fewer cases so that the whole
/// suite stays within the CI budget (the Release run keeps the full counts).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#else
inline constexpr bool kSanitized = false;
#endif

}  // namespace gvdtg::test
