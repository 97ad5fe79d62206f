#pragma once
// GMIX_BUILD_ID: what must match exactly between the kernel and a plugin.
#include <Eigen/Core>
#include <gmix/core/version.hpp>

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
#define GMIX_BUILD_ID                                                                              \
    GMIX_COMPILER_ID " c++" GMIX_CXX_ID_ " real8 eigen" GMIX_EIGEN_ID_ " gmix" GMIX_KERNEL_ID_
