/* version.c: the library's version, from configure (PACKAGE_VERSION). */
#include "config.h"
#include "shellbd/version.h"

const char *shellbd_version(void) { return PACKAGE_VERSION; }
