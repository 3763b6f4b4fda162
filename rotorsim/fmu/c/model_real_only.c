/* model_real_only.c: the part of model.h a model with Real variables only, and no use for input
 * derivatives, implements alike: the magnetic-bearing controller (amb_model.c) and the drive (motor_model.c). */
#include <stdio.h>

#include "model.h"

int model_get_integer(const Model *m, unsigned vr, int *value, char *msg, size_t len) {
    (void)m; (void)value;
    snprintf(msg, len, "unknown Integer value reference %u (this FMU has no Integer variables)", vr);
    return -1;
}

int model_check_integer(const Model *m, unsigned vr, int value, int parameters_settable, char *msg, size_t len) {
    (void)parameters_settable;
    return model_get_integer(m, vr, &value, msg, len);
}

void model_set_integer(Model *m, unsigned vr, int value) { (void)m; (void)vr; (void)value; }

int model_check_input_derivative(const Model *m, unsigned vr, int order, double value, char *msg, size_t len) {
    (void)m; (void)order; (void)value;
    snprintf(msg, len, "value reference %u: this FMU has no use for input derivatives "
             "(canInterpolateInputs = false)", vr);
    return -1;
}

void model_set_input_derivative(Model *m, unsigned vr, double value) { (void)m; (void)vr; (void)value; }
