/* shellbd/version.h */
#ifndef SHELLBD_VERSION_H
#define SHELLBD_VERSION_H
/* The library's version string ("0.1.0"). */
const char *shellbd_version(void);
#endif
