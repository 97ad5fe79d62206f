#pragma once
// Writing a plugin:
//
//   #include <gmix/plugin/plugin.hpp>
//   class MyObserver : public gmix::Observer { public: explicit MyObserver(gmix::Params& p); ... };
//   GMIX_PLUGIN("my_plugin", "1.0.0",
//               GMIX_OBSERVER(MyObserver, "my_observer", "What it measures"));
//
// The constructor reads its keys from Params; unknown keys are reported by the kernel afterwards.
// This header brings the component interfaces (gmix/scene/component.hpp) and the registration
// macros only; a plugin includes what else it uses (a reader: gmix/io/trajectory.hpp; an observer
// that writes results: gmix/io/result_sink.hpp; a scene view: gmix/scene/scene.hpp).
#include <gmix/plugin/abi.h>
#include <gmix/plugin/build_id.hpp>
#include <gmix/scene/component.hpp>

#include <type_traits>

namespace gmix::detail {
template <class T>
void* create_component(void* params) {
    Component* c = new T(*static_cast<Params*>(params));
    return c;
}
template <class T>
void destroy_component(void* c) {
    delete static_cast<Component*>(c);
}
/// T::kParts (the laws a composed contact model is made of), or NULL.
template <class T>
constexpr const char* component_parts() {
    if constexpr (requires { T::kParts; })
        return T::kParts;
    else
        return nullptr;
}
template <class Base, class T>
constexpr bool check_kind() {
    static_assert(std::is_base_of_v<Base, T>, "component registered under the wrong kind");
    static_assert(std::is_constructible_v<T, Params&>, "component needs a T(gmix::Params&) ctor");
    return true;
}
} // namespace gmix::detail

#define GMIX_COMPONENT_(KIND, BASE, TYPE, NAME, SLOTS, SUMMARY)                                    \
    gmix_component_desc {                                                                          \
        (::gmix::detail::check_kind<BASE, TYPE>(), KIND), NAME, SLOTS, SUMMARY,                    \
            &::gmix::detail::create_component<TYPE>, &::gmix::detail::destroy_component<TYPE>,     \
            ::gmix::detail::component_parts<TYPE>()                                                \
    }
/// Contact models declare the slots they can fill once, as static constexpr unsigned kSlots.
#define GMIX_CONTACT(TYPE, NAME, SUMMARY)                                                          \
    GMIX_COMPONENT_(GMIX_KIND_CONTACT, ::gmix::ContactModel, TYPE, NAME, TYPE::kSlots, SUMMARY)
#define GMIX_GEOMETRY(TYPE, NAME, SUMMARY)                                                         \
    GMIX_COMPONENT_(GMIX_KIND_GEOMETRY, ::gmix::Geometry, TYPE, NAME, 0u, SUMMARY)
#define GMIX_INTEGRATOR(TYPE, NAME, SUMMARY)                                                       \
    GMIX_COMPONENT_(GMIX_KIND_INTEGRATOR, ::gmix::Integrator, TYPE, NAME, 0u, SUMMARY)
#define GMIX_OBSERVER(TYPE, NAME, SUMMARY)                                                         \
    GMIX_COMPONENT_(GMIX_KIND_OBSERVER, ::gmix::Observer, TYPE, NAME, 0u, SUMMARY)
#define GMIX_SOURCE(TYPE, NAME, SUMMARY)                                                           \
    GMIX_COMPONENT_(GMIX_KIND_SOURCE, ::gmix::Source, TYPE, NAME, 0u, SUMMARY)
#define GMIX_READER(TYPE, NAME, SUMMARY)                                                           \
    GMIX_COMPONENT_(GMIX_KIND_READER, ::gmix::TrajectoryReader, TYPE, NAME, 0u, SUMMARY)

#define GMIX_PLUGIN(NAME, VERSION, ...)                                                            \
    namespace {                                                                                    \
    const gmix_component_desc gmix_components_[] = {__VA_ARGS__};                                  \
    const gmix_plugin_desc gmix_plugin_desc_ = {                                                   \
        GMIX_ABI_VERSION,                                                                          \
        sizeof(gmix_plugin_desc),                                                                  \
        GMIX_BUILD_ID,                                                                             \
        NAME,                                                                                      \
        VERSION,                                                                                   \
        static_cast<uint32_t>(sizeof(gmix_components_) / sizeof(gmix_components_[0])),             \
        gmix_components_};                                                                         \
    }                                                                                              \
    extern "C" __attribute__((visibility("default"))) const gmix_plugin_desc* gmix_plugin_entry(   \
        void) {                                                                                    \
        return &gmix_plugin_desc_;                                                                 \
    }
