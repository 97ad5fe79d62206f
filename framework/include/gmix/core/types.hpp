#pragma once
// Basic types shared by the kernel and every plugin.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gmix/core/api.hpp>

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

namespace gmix {

using Real = double;
/// sizeof(Real), for the build id (a preprocessor constant); checked against the type below.
#define GMIX_REAL_BYTES 8
static_assert(sizeof(Real) == GMIX_REAL_BYTES, "GMIX_REAL_BYTES must be sizeof(Real)");
using Vec3 = Eigen::Vector3d;
using Index = std::int32_t;

inline constexpr Real kInf = std::numeric_limits<Real>::infinity();

struct Aabb {
    Vec3 lo{kInf, kInf, kInf};
    Vec3 hi{-kInf, -kInf, -kInf};
    void expand(const Vec3& p) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    bool valid() const { return (lo.array() <= hi.array()).all(); }
};

/// Base of every gmix error. The CLI prints what() on one line.
class GMIX_API Error : public std::runtime_error {
public:
    ~Error() override;
    using std::runtime_error::runtime_error;
};

/// Bad input: configuration, plugin files, command line. The CLI exits with code 2.
class GMIX_API ConfigError : public Error {
public:
    ~ConfigError() override;
    using Error::Error;
};

/// A plugin could not be loaded or does not match this kernel (also exit code 2).
class GMIX_API PluginError : public ConfigError {
public:
    ~PluginError() override;
    using ConfigError::ConfigError;
};

/// The simulation became invalid while running (NaN, overlap tripwire). Exit code 3.
class GMIX_API RuntimeError : public Error {
public:
    ~RuntimeError() override;
    using Error::Error;
};

} // namespace gmix
