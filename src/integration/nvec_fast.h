/* Optimised serial N_Vector operations (nvec_fast.c): bit-identical to SUNDIALS'. */
#ifndef TSG_INTEGRATION_NVEC_FAST_H
#define TSG_INTEGRATION_NVEC_FAST_H

#include <sundials/sundials_nvector.h>

/* Replaces the hot operations of serial vector @p v (its clones inherit them). */
void tsgi_nvec_fast(N_Vector v);

#endif
