#pragma once
// Symbols of the kernel that plugins use are exported with default visibility; plugins themselves
// are built with hidden visibility and export only gmix_plugin_entry.
#define GMIX_API __attribute__((visibility("default")))
