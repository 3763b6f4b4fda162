/* resource.h: the rotor data an FMU instance reads from resources/rotor.bin.
 *
 * The file is written by rotorsim/fmu/resource.py, whose docstring is the
 * format's specification; resource.c repeats the layout next to the reader.
 */
#ifndef ROTORSIM_RESOURCE_H
#define ROTORSIM_RESOURCE_H

#include "drive_curve.h"
#include "internal.h"

#include <stddef.h>
#include <stdint.h>

#define ROTOR_RESOURCE_FILE "rotor.bin"
#define ROTOR_RESOURCE_VERSION 5u
/* The most values (1 + 2 n_obs per sample) an output buffer may hold. */
#define ROTOR_MAX_BUFFER_VALUES (1u << 24)
#define ROTOR_GUID_BYTES 48
#define ROTOR_MAX_KD 8

/* Parameter values: the defaults come from the resource, the current values
 * live in the model state. */
typedef struct {
    double internal_step;                        /* s */
    double alpha, beta;                          /* Rayleigh damping: 1/s, s */
    double unbalance_me, unbalance_phase;        /* kg m, rad */
    double backward_amplitude, backward_phase;   /* N, rad */
    double ratio_amplitude, ratio_n, ratio_phase; /* N, 1, rad */
    double gravity;                              /* m/s^2 along -y: the weight -j gravity weight[] */
    int unbalance_node, backward_node, ratio_node;
    int sample_every;                            /* 0: no buffering (default, not in the file) */
    /* The drive of a torque-driven FMU (resources/drive.bin; all 0 without one).  curve: dc
     * stall_torque, no_load_speed; induction breakdown_torque, synchronous_speed, breakdown_slip. */
    double curve[3];
    double load_torque, drag, inertia;           /* N m, N m s, kg m^2 (the total J: rotor and motor) */
    double ramp, start_supply, start_speed;      /* s, 1, rad/s */
} RotorParams;

/* A bearing (resource_bearings.c): its free z DOF and its PCHIP pieces,
 * pieces[(r * max(n_points - 1, 1) + i) * 4 + c], rows kxx, kyy, kxy, kyx, cxx, cyy, cxy, cyx. */
typedef struct {
    int dof, n_points;
    const double *speed, *pieces;
} RotorBearing;

/* A torque-driven FMU's drive (resource_drive.c): its curve, and a table's PCHIP pieces
 * pieces[4 i + c] on [speed[i], speed[i + 1]]: c0 d^3 + c1 d^2 + c2 d + c3, d = W - speed[i]. */
#define DRIVE_RESOURCE_FILE "drive.bin"
#define DRIVE_RESOURCE_VERSION 1u
typedef struct {
    int curve, n_points;                         /* n_points: a table's (0 for the other curves) */
    double *speed, *pieces;
} RotorDrive;

/* The immutable model data.  Matrices are real, in row band storage:
 * entry (i, j), |i - j| <= kd, is at [i * (2 kd + 1) + (j - i + kd)]. */
typedef struct {
    char guid[ROTOR_GUID_BYTES + 1];
    int n_dof, kd, n_nodes, n_obs, n_ports;
    double *K, *M, *G, *Cs;   /* Cs: support dampers; C = alpha M + beta K + Cs */
    int *node_dof;            /* free-DOF index of each node's z, -1 if pinned */
    int *observed;            /* node of each observed output group */
    int *ports;               /* node of each port (never a pinned one) */
    int buffer;               /* samples the output buffer holds (model_buffer.c); 0: none */
    double *weight;           /* (M t) over the free DOF per unit gravity (t: 1 on every z) */
    RotorParams defaults;
    int n_bearings;           /* 0: the complex path; else the real interleaved one (model_bearings.c) */
    RotorBearing *bearings;
    double *bearing_values;   /* storage of the bearings' speeds and pieces */
    RotorDrive *drive;        /* NULL: the speed is an input; else torque-driven (model_drive.c) */
} RotorData;

/* Read and check the file at path.  Returns 0 and sets *out, or returns -1
 * with a message in msg (never NULL-terminated beyond len). */
ROTORSIM_INTERNAL int rotor_data_read(const char *path, RotorData **out, char *msg, size_t len);
ROTORSIM_INTERNAL void rotor_data_free(RotorData *data);

/* The bearing section (resource_bearings.c).  bytes: its size within avail bytes, -1 if it does
 * not fit (*doubles: the float64 count it holds); parse: fills d (-1: out of memory); check: 0, or
 * -1 when a DOF is out of range, a speed table not ascending or a value not finite. */
ROTORSIM_INTERNAL long long bearing_section_bytes(const unsigned char *p, size_t avail, size_t *doubles);
ROTORSIM_INTERNAL int bearing_section_parse(const unsigned char *p, RotorData *d);
ROTORSIM_INTERNAL int bearing_section_check(const RotorData *d);

/* The whole file at path (malloc'ed, *size its bytes), or NULL with a message; CRC-32 as zlib.crc32. */
ROTORSIM_INTERNAL unsigned char *resource_slurp(const char *path, size_t *size, char *msg, size_t len);
ROTORSIM_INTERNAL uint32_t resource_crc32(const unsigned char *p, size_t n);

/* The drive resource at path, if there is one (resource_drive.c): 0 with d->drive set (NULL when the
 * file does not exist) and its defaults in d->defaults, or -1 with a message. */
ROTORSIM_INTERNAL int drive_data_read(const char *path, RotorData *d, char *msg, size_t len);

#endif
