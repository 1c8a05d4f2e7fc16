#pragma once
// Versions of the aom SDK. AOM_SDK_ABI_VERSION changes whenever a type or a
// virtual function that crosses the plugin boundary changes; the host refuses
// plugins built against another value. It is a macro (not a constexpr) so that
// the test suite can build a plugin "from another SDK" by redefining it.

#define AOM_VERSION_MAJOR 0
#define AOM_VERSION_MINOR 1
#define AOM_VERSION_PATCH 0
#define AOM_VERSION_STRING "0.1.0"

#ifndef AOM_SDK_ABI_VERSION
#define AOM_SDK_ABI_VERSION 9
#endif
