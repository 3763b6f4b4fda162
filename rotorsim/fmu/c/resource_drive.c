/* resource_drive.c: read and check resources/drive.bin, the drive of a torque-driven FMU
 * (format version 1).  Without the file the FMU's speed is an input and rotor.bin is all
 * there is; with it the speed is a state (model_drive.c).
 *
 * Layout (little-endian; the specification is rotorsim/fmu/drive_fmu.py):
 *
 *   offset  bytes  type         field
 *   0       8      char[8]      magic "ROTORDRV"
 *   8       4      uint32       version (1)
 *   12      4      uint32       curve: 1 dc, 2 table, 3 induction
 *   16      4      uint32       n_points: a table's (>= 2), 0 for the other curves
 *   20      4      uint32       file_bytes: the whole file, CRC included
 *   24      48     char[48]     guid, NUL padded: rotor.bin's (the two files belong together)
 *   72      72     float64[9]   defaults: curve[3], load_torque, drag, inertia, ramp,
 *                               start_supply, start_speed
 *   144            float64[n_points]            speed (rad/s, strictly increasing)
 *                  float64[n_points - 1][4]     PCHIP pieces (resource.h)
 *   end-4   4      uint32       CRC-32 (as zlib.crc32) of every byte before it
 *
 * The defaults are checked with the parameters' own checks (model_check_params).
 */
#include "model_private.h"
#include "resource.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DRIVE_HEADER_BYTES 144u
#define DRIVE_N_REALS 9
#define MAX_TABLE_POINTS 100000u

static uint32_t rd_u32(const unsigned char *p) { uint32_t v; memcpy(&v, p, 4); return v; }
static double rd_f64(const unsigned char *p) { double v; memcpy(&v, p, 8); return v; }

static int refuse(char *msg, size_t len, const char *path, const char *what) {
    snprintf(msg, len, "resource file '%s': %s", path, what);
    return -1;
}

/* The framing: magic, version, curve, sizes, length, CRC, guid. */
static int check_framing(const unsigned char *b, size_t size, const RotorData *d, const char *path, char *msg,
                         size_t len) {
    char what[256];
    if (size < DRIVE_HEADER_BYTES + 4) {
        snprintf(what, sizeof what, "truncated: %zu bytes, a header needs %u", size, DRIVE_HEADER_BYTES + 4);
        return refuse(msg, len, path, what);
    }
    if (memcmp(b, "ROTORDRV", 8) != 0) return refuse(msg, len, path, "not a rotorsim drive resource (bad magic)");
    if (rd_u32(b + 8) != DRIVE_RESOURCE_VERSION) {
        snprintf(what, sizeof what, "Expected drive format version %u but was %u (a newer rotorsim wrote it?)",
                 DRIVE_RESOURCE_VERSION, rd_u32(b + 8));
        return refuse(msg, len, path, what);
    }
    const uint32_t curve = rd_u32(b + 12), points = rd_u32(b + 16);
    const int table = curve == DRIVE_TABLE;
    if (curve < DRIVE_DC || curve > DRIVE_INDUCTION || (table && (points < 2 || points > MAX_TABLE_POINTS)) ||
        (!table && points != 0)) {
        snprintf(what, sizeof what, "Expected curve 1 (dc), 2 (table, >= 2 points) or 3 (induction) but was curve "
                 "%u with %u points", curve, points);
        return refuse(msg, len, path, what);
    }
    const size_t expected = DRIVE_HEADER_BYTES + 8 * (size_t)points + (table ? 32 * ((size_t)points - 1) : 0) + 4;
    if (rd_u32(b + 20) != expected || size != expected) {
        snprintf(what, sizeof what, "Expected %zu bytes but the header says %u and the file has %zu", expected,
                 rd_u32(b + 20), size);
        return refuse(msg, len, path, what);
    }
    if (resource_crc32(b, size - 4) != rd_u32(b + size - 4)) return refuse(msg, len, path, "corrupt (CRC-32 mismatch)");
    if (memchr(b + 24, 0, ROTOR_GUID_BYTES) == NULL || strcmp((const char *)b + 24, d->guid) != 0)
        return refuse(msg, len, path, "its guid is not rotor.bin's: the two files are from different FMUs");
    return 0;
}

/* The table: finite, strictly increasing speeds and finite pieces. */
static int table_ok(const RotorDrive *r) {
    for (int i = 0; i < r->n_points; i++)
        if (!isfinite(r->speed[i]) || (i > 0 && !(r->speed[i] > r->speed[i - 1]))) return 0;
    for (int i = 0; i < 4 * (r->n_points - 1); i++)
        if (!isfinite(r->pieces[i])) return 0;
    return 1;
}

static int parse(const unsigned char *b, RotorData *d) {
    RotorDrive *r = calloc(1, sizeof *r);
    if (!r) return -1;
    r->curve = (int)rd_u32(b + 12);
    r->n_points = (int)rd_u32(b + 16);
    const size_t values = r->n_points ? 5 * (size_t)r->n_points - 4 : 0;
    if (values && !(r->speed = malloc(values * sizeof(double)))) { free(r); return -1; }
    for (size_t i = 0; i < values; i++) r->speed[i] = rd_f64(b + DRIVE_HEADER_BYTES + 8 * i);
    r->pieces = r->speed ? r->speed + r->n_points : NULL;
    double v[DRIVE_N_REALS];
    for (int k = 0; k < DRIVE_N_REALS; k++) v[k] = rd_f64(b + 72 + 8 * k);
    RotorParams *q = &d->defaults;
    q->curve[0] = v[0]; q->curve[1] = v[1]; q->curve[2] = v[2];
    q->load_torque = v[3]; q->drag = v[4]; q->inertia = v[5];
    q->ramp = v[6]; q->start_supply = v[7]; q->start_speed = v[8];
    d->drive = r;
    return 0;
}

int drive_data_read(const char *path, RotorData *d, char *msg, size_t len) {
    FILE *probe = fopen(path, "rb");
    if (!probe && errno == ENOENT) return 0;      /* no drive: the speed is an input */
    if (probe) fclose(probe);
    size_t size = 0;
    unsigned char *b = resource_slurp(path, &size, msg, len);
    if (!b) return -1;
    int status = check_framing(b, size, d, path, msg, len);
    if (!status && parse(b, d)) status = refuse(msg, len, path, "out of memory");
    free(b);
    if (status) return -1;
    if (d->drive->curve == DRIVE_TABLE && !table_ok(d->drive))
        return refuse(msg, len, path, "the table's speeds do not increase strictly or a value is not finite");
    if (d->n_bearings)
        return refuse(msg, len, path, "a torque-driven rotor takes no bearings (rotor.bin has them)");
    if ((uint64_t)d->buffer * BUFFER_ROW(d) > ROTOR_MAX_BUFFER_VALUES)
        return refuse(msg, len, path, "the output buffer's rows with the drive's columns exceed the values a "
                      "buffer may hold");
    return 0;
}
