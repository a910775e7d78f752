/* tsgflow paper: the physics checks and the added-mass section of REPORT.md (issue #10
 * §1, §7), called once by cli/paper.c. */
#ifndef TSG_CLI_PAPER_PHYSICS_H
#define TSG_CLI_PAPER_PHYSICS_H

#include <stdio.h>

#include "tsgflow.h"

/// Headline figures the study measured, for the stored-reference checks.
typedef struct {
  const tsg_model *water; ///< Ex. 1 in water (finalised): mb and mA per bar
  double period_vacuum;   ///< s, Ex. 1 dominant period without fluid
  double period_water;    ///< s, Ex. 1 in water
  double ratio;           ///< measured period ratio water/vacuum
  double contact_vacuum;  ///< s, Ex. 3 first ground contact without fluid
  double contact_water;   ///< s, Ex. 3 in water
  double drift_3ms;       ///< m, Ex. 2 x-drift of nodes 4-6 at 3 m/s
  double output_dt;       ///< s, --output-dt (NAN: the models' own)
} paper_physics_in;

/// Writes the section "Physics checks and added-mass laws" to @p f, with its checks in
/// the report's format (and on stderr), counted in *passed and *failed: the period ratio
/// against √((mb + mA)/mb) of the model, the headline figures against stored references,
/// the energy books of the four added-mass laws in an ideal fluid; and a table of the
/// headline figures under each law.
void paper_physics(FILE *f, const paper_physics_in *in, int *passed, int *failed);

/// The paper's 3-bar prism (§6) before the case's settings: radius 0.25 m, height 0.5 m,
/// twist 150°, bars 0.5 kg of 0.04 m, strings 2000 N/m and 0.1 N·s/m, 5 s (cli/paper.c).
tsg_prism_def paper_prism_base(void);

#endif
