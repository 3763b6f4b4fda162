/* internal.h: functions of the FMU that are not FMI functions are hidden, so that any
 * build of the sources (also an importer's, without -fvisibility=hidden) exports only fmi2*. */
#ifndef ROTORSIM_INTERNAL_H
#define ROTORSIM_INTERNAL_H

#if defined(__GNUC__)
#define ROTORSIM_INTERNAL __attribute__((visibility("hidden")))
#else
#define ROTORSIM_INTERNAL
#endif

#endif
