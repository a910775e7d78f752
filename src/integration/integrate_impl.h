/* Private layout of a tsg_sim (src/integration/integrate.c). */
#ifndef TSG_INTEGRATE_IMPL_H
#define TSG_INTEGRATE_IMPL_H

#include <signal.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

#include "dynamics/dynamics.h"
#include "model/model_impl.h"

struct tsg_sim {
  const tsg_model *m;
  tsg_sim_options o;
  tsgi_dyn *dyn;
  SUNContext ctx;
  N_Vector y;    /* integrator state at tn */
  N_Vector yout; /* interpolated state at t */
  void *mem;     /* ARKODE ERKStep or CVODE memory */
  SUNMatrix J;
  SUNLinearSolver LS;
  double t;             /* time of the output state */
  double tn;            /* time the integrator has reached */
  double *n, *nd, *ndd; /* full-coordinate scratch */
  double *l0;           /* rest lengths in force (ns) */
  double *l0_ctrl;      /* rest lengths from the controller at the last evaluation */
  double *fxyz, *fvel;  /* file-node scratch for the controller */
  tsg_controller_fn ctrl;
  void *ctrl_user;
  int ctrl_status; /* last non-zero return of the controller */
  long rhs_evals, steps, failed, steps_base, failed_base;
  double last_h;
  double max_bar_err, max_con_err, first_contact;
  int root_active;
  int project_pending;
  tsg_status rhs_status;
  int bad_node;    /* node whose acceleration became non-finite */
  double bad_time; /* when */
  tsg_status failed_status;
  volatile sig_atomic_t interrupt;
  char err[512];
  char solver_msg[384];
};

#endif
