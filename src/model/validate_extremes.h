/* Checks of tsg_model_finalize() beyond single values (issue #11): enums out of range,
 * and finite but extreme values that would make the equations of motion meaningless. */
#ifndef TSG_VALIDATE_EXTREMES_H
#define TSG_VALIDATE_EXTREMES_H

#include "model/model_impl.h"

/* The largest ratio of two bar masses (axial mass against transverse mass with the added
 * mass) a model with constraints may have: the constrained solves lose about
 * log10(ratio) of double precision's 16 digits, and refuse near 1e13 (pivot ratio). */
#define TSGI_MASS_RATIO_LIMIT 1e12

/* Every enum field of the definitions within its range (before any other validation):
 * TSG_ERR_INPUT with the field named, or TSG_OK. */
tsg_status tsgi_model_check_enums(tsg_model *m);

/* After the derived form is built (masses, added masses, constraint rows): an infinite
 * added mass, and mass ratios beyond TSGI_MASS_RATIO_LIMIT in a constrained model, with
 * the member named. TSG_ERR_INPUT or TSG_OK. */
tsg_status tsgi_model_check_extremes(tsg_model *m);

#endif
