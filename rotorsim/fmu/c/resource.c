/* resource.c: read and check resources/rotor.bin (format version 5).
 *
 * Layout (little-endian; the specification is rotorsim/fmu/resource.py):
 *
 *   offset  bytes  type         field
 *   0       8      char[8]      magic "ROTORFMU"
 *   8       4      uint32       version (5)
 *   12      4      uint32       header_bytes (192)
 *   16      8      uint64       file_bytes: the whole file, CRC included
 *   24      4      uint32       n_dof   (free DOF)
 *   28      4      uint32       kd      (half-bandwidth, 3)
 *   32      4      uint32       n_nodes
 *   36      4      uint32       n_obs   (observed nodes)
 *   40      48     char[48]     guid, NUL padded
 *   88      88     float64[11]  defaults: internal_step, alpha, beta,
 *                               unbalance_me, unbalance_phase,
 *                               backward_amplitude, backward_phase,
 *                               ratio_amplitude, ratio_n, ratio_phase, gravity
 *   176     16     int32[4]     defaults: unbalance_node, backward_node,
 *                               ratio_node; then n_ports
 *   192            float64[n_dof][2kd+1]  K, then M, G, Cs (row band storage)
 *                  int32[n_nodes]         node_dof (-1: pinned)
 *                  int32[n_obs]           observed nodes
 *                  int32[n_ports]         port nodes (none pinned)
 *                  uint32                 buffer: samples of the output buffer (0: none)
 *                  float64[n_dof]         weight: (M t) per unit gravity
 *                  the bearing section    (resource_bearings.c)
 *   end-4   4      uint32       CRC-32 (as zlib.crc32) of every byte before it
 *
 * Every check failure returns -1 with a message; nothing is half-built.
 */
#include "resource.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define HEADER_BYTES 192u
#define N_REALS 11
#define INTEGERS_AT (88u + 8u * N_REALS)
#define MAX_NODES 10000000u
#define MAX_FILE_BYTES (1u << 30)

static int fail(char *msg, size_t len, const char *what, const char *path) {
    snprintf(msg, len, "resource file '%s': %s", path, what);
    return -1;
}

uint32_t resource_crc32(const unsigned char *p, size_t n) {
    uint32_t table[256];
    for (uint32_t i = 0; i < 256; i++) {
        uint32_t c = i;
        for (int k = 0; k < 8; k++) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
        table[i] = c;
    }
    uint32_t crc = 0xFFFFFFFFu;
    for (size_t i = 0; i < n; i++) crc = table[(crc ^ p[i]) & 0xFFu] ^ (crc >> 8);
    return ~crc;
}

static uint32_t u32(const unsigned char *p) { uint32_t v; memcpy(&v, p, 4); return v; }
static uint64_t u64(const unsigned char *p) { uint64_t v; memcpy(&v, p, 8); return v; }
static int32_t i32(const unsigned char *p) { int32_t v; memcpy(&v, p, 4); return v; }
static double f64(const unsigned char *p) { double v; memcpy(&v, p, 8); return v; }

unsigned char *resource_slurp(const char *path, size_t *size, char *msg, size_t len) {
    FILE *f = fopen(path, "rb");
    if (!f) {
        char what[256];
        snprintf(what, sizeof what, "cannot open it (%s)", strerror(errno));
        fail(msg, len, what, path);
        return NULL;
    }
    unsigned char *buf = NULL;
    long n = -1;
    if (fseek(f, 0, SEEK_END) == 0) n = ftell(f);
    if (n < 0 || fseek(f, 0, SEEK_SET) != 0) {
        fail(msg, len, "cannot determine its size", path);
    } else if ((unsigned long)n > MAX_FILE_BYTES) {
        fail(msg, len, "not a regular file, or larger than 1 GiB", path);
    } else if (!(buf = malloc(n > 0 ? (size_t)n : 1))) {
        fail(msg, len, "out of memory", path);
    } else if (fread(buf, 1, (size_t)n, f) != (size_t)n) {
        fail(msg, len, "read error", path);
        free(buf);
        buf = NULL;
    }
    fclose(f);
    *size = (size_t)n;
    return buf;
}

static int check_header(const unsigned char *b, size_t size, const char *path, char *msg, size_t len) {
    char what[256];
    if (size < HEADER_BYTES + 4) {
        snprintf(what, sizeof what, "truncated: %zu bytes, a header needs %u", size, HEADER_BYTES + 4);
        return fail(msg, len, what, path);
    }
    if (memcmp(b, "ROTORFMU", 8) != 0) return fail(msg, len, "not a rotorsim resource (bad magic)", path);
    if (u32(b + 8) != ROTOR_RESOURCE_VERSION) {
        snprintf(what, sizeof what, "Expected format version %u but was %u", ROTOR_RESOURCE_VERSION, u32(b + 8));
        return fail(msg, len, what, path);
    }
    if (u32(b + 12) != HEADER_BYTES) {
        snprintf(what, sizeof what, "Expected header_bytes = %u but was %u", HEADER_BYTES, u32(b + 12));
        return fail(msg, len, what, path);
    }
    uint32_t n_dof = u32(b + 24), kd = u32(b + 28), n_nodes = u32(b + 32), n_obs = u32(b + 36);
    uint32_t n_ports = u32(b + INTEGERS_AT + 12);
    if (n_nodes < 2 || n_nodes > MAX_NODES || n_dof < 1 || n_dof > 2 * n_nodes || kd < 1 ||
        kd > ROTOR_MAX_KD || n_obs > n_nodes || n_ports > n_nodes) {
        snprintf(what, sizeof what, "inconsistent sizes n_dof = %u, kd = %u, n_nodes = %u, n_obs = %u, n_ports = %u",
                 n_dof, kd, n_nodes, n_obs, n_ports);
        return fail(msg, len, what, path);
    }
    const uint64_t fixed = HEADER_BYTES + 4ull * 8ull * n_dof * (2ull * kd + 1ull) +
                           4ull * (n_nodes + n_obs + n_ports) + 4ull + 8ull * n_dof;
    long long bearing_bytes = fixed + 4 <= size ? bearing_section_bytes(b + fixed, size - 4 - fixed, NULL) : -1;
    if (bearing_bytes < 0) {
        snprintf(what, sizeof what, "the bearing section at offset %llu does not fit the file's %zu bytes",
                 (unsigned long long)fixed, size);
        return fail(msg, len, what, path);
    }
    uint64_t expected = fixed + (uint64_t)bearing_bytes + 4ull;
    if (u64(b + 16) != expected || size != expected) {
        snprintf(what, sizeof what, "Expected %llu bytes but the header says %llu and the file has %zu",
                 (unsigned long long)expected, (unsigned long long)u64(b + 16), size);
        return fail(msg, len, what, path);
    }
    if (resource_crc32(b, size - 4) != u32(b + size - 4)) return fail(msg, len, "corrupt (CRC-32 mismatch)", path);
    const uint64_t buffer = u32(b + fixed - 4 - 8ull * n_dof);
    if (buffer * (1ull + 2ull * n_obs) > ROTOR_MAX_BUFFER_VALUES) {
        snprintf(what, sizeof what, "Expected buffer * (1 + 2 n_obs) <= %u values but buffer = %llu with n_obs = %u",
                 ROTOR_MAX_BUFFER_VALUES, (unsigned long long)buffer, n_obs);
        return fail(msg, len, what, path);
    }
    if (memchr(b + 40, 0, ROTOR_GUID_BYTES) == NULL) return fail(msg, len, "guid is not NUL terminated", path);
    return 0;
}

static int check_band(const double *a, int n, int kd, int positive_diagonal) {
    const int w = 2 * kd + 1;
    for (int i = 0; i < n; i++) {
        for (int d = 0; d < w; d++) {
            const int j = i + d - kd;
            const double v = a[i * w + d];
            if (!isfinite(v) || ((j < 0 || j >= n) && v != 0.0)) return -1;
        }
        if (positive_diagonal && !(a[i * w + kd] > 0.0)) return -1;
    }
    return 0;
}

static int check_finite(const double *a, int n) {
    for (int i = 0; i < n; i++)
        if (!isfinite(a[i])) return -1;
    return 0;
}

static int check_maps(const RotorData *d) {
    int pinned = 0;
    for (int i = 0; i < d->n_nodes; i++) {
        if (d->node_dof[i] == -1) { pinned++; continue; }
        if (d->node_dof[i] != 2 * i - pinned) return -1;
    }
    if (d->n_dof != 2 * d->n_nodes - pinned) return -1;
    for (int k = 0; k < d->n_obs; k++)
        if (d->observed[k] < 0 || d->observed[k] >= d->n_nodes) return -1;
    for (int k = 0; k < d->n_ports; k++)
        if (d->ports[k] < 0 || d->ports[k] >= d->n_nodes || d->node_dof[d->ports[k]] < 0) return -1;
    return 0;
}

static int parse(const unsigned char *b, RotorData *d) {
    memcpy(d->guid, b + 40, ROTOR_GUID_BYTES);
    d->guid[ROTOR_GUID_BYTES] = '\0';
    const unsigned char *p = b + 88;
    double r[N_REALS];
    for (int k = 0; k < N_REALS; k++) r[k] = f64(p + 8 * k);
    RotorParams *q = &d->defaults;
    q->internal_step = r[0]; q->alpha = r[1]; q->beta = r[2];
    q->unbalance_me = r[3]; q->unbalance_phase = r[4];
    q->backward_amplitude = r[5]; q->backward_phase = r[6];
    q->ratio_amplitude = r[7]; q->ratio_n = r[8]; q->ratio_phase = r[9]; q->gravity = r[10];
    q->unbalance_node = i32(b + INTEGERS_AT); q->backward_node = i32(b + INTEGERS_AT + 4);
    q->ratio_node = i32(b + INTEGERS_AT + 8);
    const size_t band = (size_t)d->n_dof * (size_t)(2 * d->kd + 1);
    p = b + HEADER_BYTES;
    double *mats[4] = {d->K, d->M, d->G, d->Cs};
    for (int m = 0; m < 4; m++, p += 8 * band) memcpy(mats[m], p, 8 * band);
    for (int i = 0; i < d->n_nodes; i++, p += 4) d->node_dof[i] = i32(p);
    for (int k = 0; k < d->n_obs; k++, p += 4) d->observed[k] = i32(p);
    for (int k = 0; k < d->n_ports; k++, p += 4) d->ports[k] = i32(p);
    d->buffer = (int)u32(p);
    p += 4;
    for (int i = 0; i < d->n_dof; i++, p += 8) d->weight[i] = f64(p);
    q->sample_every = 0;
    return bearing_section_parse(p, d);
}

static RotorData *alloc_data(const unsigned char *b) {
    RotorData *d = calloc(1, sizeof *d);
    if (!d) return NULL;
    d->n_dof = (int)u32(b + 24); d->kd = (int)u32(b + 28);
    d->n_nodes = (int)u32(b + 32); d->n_obs = (int)u32(b + 36); d->n_ports = (int)u32(b + INTEGERS_AT + 12);
    const size_t band = (size_t)d->n_dof * (size_t)(2 * d->kd + 1);
    d->K = malloc((4 * band + (size_t)d->n_dof) * sizeof(double));
    d->node_dof = malloc((size_t)(d->n_nodes + d->n_obs + d->n_ports + 1) * sizeof(int));
    if (!d->K || !d->node_dof) { rotor_data_free(d); return NULL; }
    d->M = d->K + band; d->G = d->M + band; d->Cs = d->G + band; d->weight = d->Cs + band;
    d->observed = d->node_dof + d->n_nodes;
    d->ports = d->observed + d->n_obs;
    return d;
}

int rotor_data_read(const char *path, RotorData **out, char *msg, size_t len) {
    const uint32_t one = 1;
    *out = NULL;
    if (*(const unsigned char *)&one != 1) return fail(msg, len, "big-endian hosts are not supported", path);
    size_t size = 0;
    unsigned char *b = resource_slurp(path, &size, msg, len);
    if (!b) return -1;
    if (check_header(b, size, path, msg, len) != 0) { free(b); return -1; }
    RotorData *d = alloc_data(b);
    if (!d) { free(b); return fail(msg, len, "out of memory", path); }
    if (parse(b, d)) { free(b); rotor_data_free(d); return fail(msg, len, "out of memory", path); }
    free(b);
    const char *bad = NULL;
    if (check_band(d->K, d->n_dof, d->kd, 0) || check_band(d->G, d->n_dof, d->kd, 0) ||
        check_band(d->Cs, d->n_dof, d->kd, 0))
        bad = "K, G or Cs holds a non-finite value or an entry outside the matrix";
    else if (check_band(d->M, d->n_dof, d->kd, 1))
        bad = "M holds a non-finite value, an entry outside the matrix or a diagonal entry <= 0";
    else if (check_finite(d->weight, d->n_dof))
        bad = "the gravity weights hold a non-finite value";
    else if (check_maps(d))
        bad = "the node-to-DOF map, the observed nodes or the port nodes are inconsistent (a port on a pinned node?)";
    else if (bearing_section_check(d))
        bad = "a bearing's DOF is out of range, its speed table not ascending or a coefficient not finite";
    if (bad) { rotor_data_free(d); return fail(msg, len, bad, path); }
    *out = d;
    return 0;
}

void rotor_data_free(RotorData *data) {
    if (!data) return;
    free(data->K);
    free(data->node_dof);
    free(data->bearings);
    free(data->bearing_values);
    if (data->drive) free(data->drive->speed);
    free(data->drive);
    free(data);
}
