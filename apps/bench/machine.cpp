// gmix bench machine: the limits of this machine for the roofline of docs/performance.md:
// memory bandwidth (STREAM-like triad and a read-only sum over arrays far larger than the
// caches) and the peak double-precision rate of fused multiply-adds, with the instruction set
// gmix is built for (the compiler's default, SSE2 on x86-64) and with AVX2+FMA where the CPU has
// them. Best and median of several repetitions per thread count.
#include "bench.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <vector>
#ifdef GMIX_HAVE_OPENMP
#include <omp.h>
#endif

// clang does not vectorise these loops in sanitizer builds and says so; the benchmark is
// meant for optimised builds, where it does
#if defined(__clang__)
#pragma clang diagnostic ignored "-Wpass-failed"
#endif

namespace gmix::bench {
namespace {

using clock_type = std::chrono::steady_clock;

double seconds_since(clock_type::time_point t0) {
    return std::chrono::duration<double>(clock_type::now() - t0).count();
}

/// a = b + s c over n doubles: 24 bytes per element as STREAM counts them.
double triad(std::vector<double>& a, const std::vector<double>& b, const std::vector<double>& c,
             double s) {
    const std::int64_t n = static_cast<std::int64_t>(a.size());
    const auto t0 = clock_type::now();
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < n; ++i) a[i] = b[i] + s * c[i];
    return seconds_since(t0);
}

/// sum of b: 8 bytes per element, read only.
double read_sum(const std::vector<double>& b, double& out) {
    const std::int64_t n = static_cast<std::int64_t>(b.size());
    double sum = 0;
    const auto t0 = clock_type::now();
#pragma omp parallel for simd schedule(static) reduction(+ : sum)
    for (std::int64_t i = 0; i < n; ++i) sum += b[i];
    out = sum;
    return seconds_since(t0);
}

/// 32 independent multiply-add chains per thread, iters rounds: 64 flops per round.
template <int W>
inline void fma_rounds(double* x, double a, double c, std::int64_t iters) {
    for (std::int64_t r = 0; r < iters; ++r) {
#pragma omp simd
        for (int k = 0; k < W; ++k) x[k] = x[k] * a + c;
    }
}

double flops_default(std::int64_t iters, double& sink) {
    const auto t0 = clock_type::now();
    double total = 0;
#pragma omp parallel reduction(+ : total)
    {
        alignas(64) double x[32];
        for (int k = 0; k < 32; ++k) x[k] = 1.0 + 1e-3 * k;
        fma_rounds<32>(x, 0.999999, 1e-7, iters);
        for (double v : x) total += v;
    }
    sink += total;
    return seconds_since(t0);
}

#if defined(__x86_64__)
__attribute__((target("avx2,fma"))) double flops_avx2(std::int64_t iters, double& sink) {
    const auto t0 = clock_type::now();
    double total = 0;
#pragma omp parallel reduction(+ : total)
    {
        alignas(64) double x[32];
        for (int k = 0; k < 32; ++k) x[k] = 1.0 + 1e-3 * k;
        for (std::int64_t r = 0; r < iters; ++r) {
#pragma omp simd
            for (int k = 0; k < 32; ++k) x[k] = __builtin_fma(x[k], 0.999999, 1e-7);
        }
        for (double v : x) total += v;
    }
    sink += total;
    return seconds_since(t0);
}
bool have_avx2_fma() {
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}
#else
double flops_avx2(std::int64_t, double&) {
    return 0;
}
bool have_avx2_fma() {
    return false;
}
#endif

double median_of(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

} // namespace

int machine(const std::vector<std::string>& args) {
    std::vector<int> threads{1, 2};
    int repeat = 7;
    std::int64_t n = std::int64_t{1} << 25; // 256 MiB per array, far beyond any cache
    std::int64_t iters = 50'000'000;
    std::string out;
    for (std::size_t k = 0; k < args.size(); ++k) {
        const std::string& a = args[k];
        auto val = [&]() -> std::string {
            if (k + 1 >= args.size())
                throw ConfigError(fmt::format("gmix bench machine: {} needs a value", a));
            return args[++k];
        };
        if (a == "--threads") {
            threads.clear();
            std::string s = val();
            for (std::size_t p = 0; p <= s.size();) {
                const std::size_t q = std::min(s.find(',', p), s.size());
                threads.push_back(
                    static_cast<int>(whole_int("--threads", s.substr(p, q - p), 1, 1024)));
                p = q + 1;
            }
        } else if (a == "--repeat") {
            repeat = static_cast<int>(whole_int("--repeat", val(), 1, 1000));
        } else if (a == "--quick") {
            repeat = 1;
            n = std::int64_t{1} << 16;
            iters = 10'000;
        } else if (a == "--out") {
            out = val();
        } else {
            throw ConfigError(fmt::format(
                "gmix bench machine: unknown option '{}' (--threads, --repeat, --quick, --out)",
                a));
        }
    }
    std::vector<double> A(static_cast<std::size_t>(n)), B(A.size()), C(A.size());
    double sink = 0;
    std::string table = fmt::format(
        "| threads | triad GB/s best (median) | read GB/s best (median) | FMA GF/s, build ISA | "
        "FMA GF/s, AVX2+FMA |\n|---|---|---|---|---|\n");
    for (int th : threads) {
#ifdef GMIX_HAVE_OPENMP
        omp_set_num_threads(th);
#endif
        // first touch by the threads that will use the pages
#pragma omp parallel for schedule(static)
        for (std::int64_t i = 0; i < n; ++i) {
            A[static_cast<std::size_t>(i)] = 0;
            B[static_cast<std::size_t>(i)] = 1.0 + 1e-9 * static_cast<double>(i);
            C[static_cast<std::size_t>(i)] = 2.0;
        }
        std::vector<double> tri, rd, fd, fa;
        for (int r = 0; r < repeat; ++r) {
            tri.push_back(24.0 * static_cast<double>(n) / triad(A, B, C, 3.0) / 1e9);
            double s = 0;
            rd.push_back(8.0 * static_cast<double>(n) / read_sum(B, s) / 1e9);
            sink += s + A[static_cast<std::size_t>(r)];
            const double fl = 64.0 * static_cast<double>(iters) * th;
            fd.push_back(fl / flops_default(iters, sink) / 1e9);
            if (have_avx2_fma()) fa.push_back(fl / flops_avx2(iters, sink) / 1e9);
        }
        auto best = [](const std::vector<double>& v) {
            return *std::max_element(v.begin(), v.end());
        };
        table += fmt::format("| {} | {:.1f} ({:.1f}) | {:.1f} ({:.1f}) | {:.2f} | {} |\n", th,
                             best(tri), median_of(tri), best(rd), median_of(rd), best(fd),
                             fa.empty() ? std::string("n/a") : fmt::format("{:.2f}", best(fa)));
    }
    fmt::print("{}", table);
    fmt::print("arrays of {} doubles ({:.0f} MiB each), {} repetitions; flops: {} rounds of 32 "
               "independent multiply-adds per thread (checksum {:.3g})\n",
               n, 8.0 * static_cast<double>(n) / (1 << 20), repeat, iters, sink);
    if (!out.empty()) {
        std::filesystem::create_directories(out);
        std::ofstream f(std::filesystem::path(out) / "machine.md");
        f << table;
        if (!f) throw ConfigError(fmt::format("gmix bench machine: cannot write '{}'", out));
    }
    return 0;
}

} // namespace gmix::bench
