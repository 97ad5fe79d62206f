/* gmix plugin ABI: the one C entry every plugin exports, and the static data it returns. */
#ifndef GMIX_PLUGIN_ABI_H
#define GMIX_PLUGIN_ABI_H
#include <stdint.h>

#define GMIX_ABI_VERSION 14u
#define GMIX_PLUGIN_ENTRY_SYMBOL "gmix_plugin_entry"

#ifdef __cplusplus
extern "C" {
#endif

enum gmix_kind {
    GMIX_KIND_CONTACT = 1,
    GMIX_KIND_GEOMETRY = 2,
    GMIX_KIND_INTEGRATOR = 3,
    GMIX_KIND_OBSERVER = 4,
    GMIX_KIND_SOURCE = 5,
    GMIX_KIND_READER = 6
};

typedef struct gmix_component_desc {
    int kind;            /* enum gmix_kind */
    const char* name;    /* the config's model: name */
    unsigned slots;      /* contact models: bitmask of gmix::Slot; 0 otherwise */
    const char* summary; /* one line */
    /* params: a gmix::Params*; returns a gmix::Component* of the kind above. May throw. */
    void* (*create)(void* params);
    void (*destroy)(void* component);
    /* contact models made of laws: the laws' names, space-separated; NULL otherwise */
    const char* parts;
} gmix_component_desc;

typedef struct gmix_plugin_desc {
    uint32_t abi_version; /* GMIX_ABI_VERSION */
    uint32_t desc_size;   /* sizeof(gmix_plugin_desc) */
    const char* build_id; /* GMIX_BUILD_ID of the headers the plugin was compiled with */
    const char* name;
    const char* version;
    uint32_t n_components;
    const gmix_component_desc* components;
} gmix_plugin_desc;

typedef const gmix_plugin_desc* (*gmix_plugin_entry_fn)(void);

#ifdef __cplusplus
}
#endif
#endif
