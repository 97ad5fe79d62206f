#pragma once
// What the command-line programs share (gmix and gmix-bench): whole-integer options and the
// mapping of gmix's errors to one "gmix: error:" line and an exit code.
#include <gmix/core/types.hpp>

#include <fmt/format.h>

#include <charconv>
#include <cstdint>
#include <exception>
#include <string>

namespace gmix::app {
/// A command-line integer, read whole ("2abc" is an error) and within [lo, hi].
inline std::int64_t whole_int(const std::string& opt, const std::string& v, std::int64_t lo,
                              std::int64_t hi) {
    std::int64_t x = 0;
    const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
    if (ec != std::errc() || end != v.data() + v.size() || x < lo || x > hi)
        throw ConfigError(
            fmt::format("{} expects an integer from {} to {}, got '{}'", opt, lo, hi, v));
    return x;
}
/// Runs f and turns gmix's errors into one "gmix: error:" line and the exit code (2 bad input,
/// 3 unstable run, 1 anything else).
template <class F>
int with_exit_codes(F&& f) {
    try {
        return f();
    } catch (const ConfigError& e) {
        fmt::print(stderr, "gmix: error: {}\n", e.what());
        return 2;
    } catch (const RuntimeError& e) {
        fmt::print(stderr, "gmix: error: {}\n", e.what());
        return 3;
    } catch (const std::exception& e) {
        fmt::print(stderr, "gmix: error: {}\n", e.what());
        return 1;
    }
}
} // namespace gmix::app
