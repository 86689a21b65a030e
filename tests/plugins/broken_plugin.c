/* Broken plugins for tests/test_plugin_controller.cpp, one source built twice:
 *   -DROVSMC_BROKEN_MISSING_UPDATE  every function but rovsmc_plugin_update: the loader must
 *                                   refuse the library, naming the symbol;
 *   -DROVSMC_BROKEN_WRONG_ABI       built against a future ABI (ROVSMC_PLUGIN_ABI_VERSION + 1):
 *                                   the loader must refuse it before calling anything else, and
 *                                   its create writes through NULL so that a call would crash;
 *   -DROVSMC_BROKEN_OLD_ABI         the same, as a library of ABI version 1 (no estimates in its
 *                                   inputs) would say. */
#include <stddef.h>

#include "rovsmc/rovsmc_plugin.h"

ROVSMC_PLUGIN_EXPORT unsigned rovsmc_plugin_abi_version(void) {
#if defined(ROVSMC_BROKEN_WRONG_ABI)
  return ROVSMC_PLUGIN_ABI_VERSION + 1u;
#elif defined(ROVSMC_BROKEN_OLD_ABI)
  return 1u;
#else
  return ROVSMC_PLUGIN_ABI_VERSION;
#endif
}

ROVSMC_PLUGIN_EXPORT int rovsmc_plugin_create(const rovsmc_plugin_parameter* parameters,
                                              size_t parameter_count,
                                              const rovsmc_plugin_vehicle* vehicle, double period,
                                              void** state, char* message, size_t message_size) {
  (void)parameters;
  (void)parameter_count;
  (void)vehicle;
  (void)period;
  (void)message;
  (void)message_size;
#if defined(ROVSMC_BROKEN_WRONG_ABI) || defined(ROVSMC_BROKEN_OLD_ABI)
  *(volatile int*)NULL = 1;
#endif
  *state = NULL;
  return 0;
}

ROVSMC_PLUGIN_EXPORT void rovsmc_plugin_reset(void* state) {
  (void)state;
}

#ifndef ROVSMC_BROKEN_MISSING_UPDATE
ROVSMC_PLUGIN_EXPORT int rovsmc_plugin_update(void* state, const rovsmc_plugin_inputs* inputs,
                                              rovsmc_plugin_outputs* outputs, char* message,
                                              size_t message_size) {
  (void)state;
  (void)inputs;
  (void)outputs;
  (void)message;
  (void)message_size;
  return 0;
}
#endif

ROVSMC_PLUGIN_EXPORT void rovsmc_plugin_destroy(void* state) {
  (void)state;
}
