#pragma once
// GMIX_BUILD_ID: what must match exactly between the kernel and a plugin.
#include <Eigen/Core>
#include <gmix/core/types.hpp>
#include <gmix/core/version.hpp>

#include <string>

#define GMIX_STR2_(x) #x
#define GMIX_STR_(x) GMIX_STR2_(x)
#if defined(__clang__)
#define GMIX_COMPILER_ID "clang-" GMIX_STR_(__clang_major__)
#elif defined(__GNUC__)
#define GMIX_COMPILER_ID "gcc-" GMIX_STR_(__GNUC__)
#else
#define GMIX_COMPILER_ID "unknown"
#endif
#define GMIX_EIGEN_ID_                                                                             \
    GMIX_STR_(EIGEN_WORLD_VERSION)                                                                 \
    "." GMIX_STR_(EIGEN_MAJOR_VERSION) "." GMIX_STR_(EIGEN_MINOR_VERSION)
#define GMIX_KERNEL_ID_ GMIX_STR_(GMIX_VERSION_MAJOR) "." GMIX_STR_(GMIX_VERSION_MINOR)
#define GMIX_CXX_ID_ GMIX_STR_(__cplusplus)
// the standard library's ABI: std::string and the containers cross the boundary
#if defined(_GLIBCXX_USE_CXX11_ABI)
#define GMIX_STDLIB_ID_ " cxx11abi" GMIX_STR_(_GLIBCXX_USE_CXX11_ABI)
#else
#define GMIX_STDLIB_ID_ ""
#endif
#if defined(_GLIBCXX_DEBUG)
#define GMIX_STDLIB_DEBUG_ID_ " glibcxx-debug"
#else
#define GMIX_STDLIB_DEBUG_ID_ ""
#endif
#define GMIX_BUILD_ID                                                                              \
    GMIX_COMPILER_ID " c++" GMIX_CXX_ID_ " real" GMIX_STR_(GMIX_REAL_BYTES)                        \
        GMIX_STDLIB_ID_ GMIX_STDLIB_DEBUG_ID_ " eigen" GMIX_EIGEN_ID_ " gmix" GMIX_KERNEL_ID_
