#pragma once
/// Checks that code throws an InputError with the expected file, frame and reason text.

#include <functional>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "engine/core/error.h"

namespace sgf::test {

/// `frame` value meaning "the error must not name a frame".
inline constexpr long long kNoFrame = -1;

/// Success when `fn` throws an InputError whose file contains `file_part`, whose frame equals
/// `frame` (kNoFrame: no frame; nullopt: not checked) and whose reason contains `reason_part`.
inline ::testing::AssertionResult ThrowsInputError(const std::function<void()>& fn,
                                                   const std::string& file_part,
                                                   std::optional<long long> frame,
                                                   const std::string& reason_part) {
    try {
        fn();
    } catch (const InputError& e) {
        const std::string what = e.what();
        if (e.file().find(file_part) == std::string::npos) {
            return ::testing::AssertionFailure()
                   << "file '" << e.file() << "' lacks '" << file_part << "' in: " << what;
        }
        if (frame && *frame == kNoFrame && e.frame()) {
            return ::testing::AssertionFailure() << "unexpected frame in: " << what;
        }
        if (frame && *frame != kNoFrame && e.frame() != frame) {
            return ::testing::AssertionFailure() << "expected frame " << *frame << " in: " << what;
        }
        if (e.reason().find(reason_part) == std::string::npos) {
            return ::testing::AssertionFailure()
                   << "reason lacks '" << reason_part << "' in: " << what;
        }
        return ::testing::AssertionSuccess() << what;
    } catch (const std::exception& e) {
        return ::testing::AssertionFailure() << "threw a non-InputError: " << e.what();
    }
    return ::testing::AssertionFailure() << "did not throw";
}

}  // namespace sgf::test
