/* Private layout of a tsg_sim (src/integration/): integrate.c (create, advance, getters,
 * setters), dense.c (dense output from the integrator's stages), fixed.c (fixed-step
 * methods and tsg_sim_step), checkpoint.c (save, restore, fingerprint). */
#ifndef TSG_INTEGRATE_IMPL_H
#define TSG_INTEGRATE_IMPL_H

#include <stdatomic.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

#include "dynamics/dynamics.h"
#include "model/model_impl.h"

#define NAUDIT 5 /* accumulated works at the end of the state */

typedef struct tsgi_stiff tsgi_stiff;
#define TSGI_RING 16 /* right-hand sides remembered for the dense output */

/* Dense output of dp45 from its own stages (Dormand-Prince continuous extension). */
typedef struct {
  int on;                   /* method dp45 */
  double *ring;             /* TSGI_RING × ny: derivatives of the last evaluations */
  double ring_t[TSGI_RING]; /* their times */
  long calls;               /* evaluations seen */
  double *k1, k1_t;         /* f at the start of the current step, and its time */
  int need_k1;              /* after a (re)start: take f(tn, yn) when it is evaluated */
  double *ynew;             /* its end, rebuilt from the stages when a root cut it */
  double *yold;             /* state at the start of the last step */
  double *rc;               /* 5 × ny interpolation coefficients of the last step */
  double t_old, t_new, h;   /* interval they cover */
  int valid;                /* rc covers [t_old, t_new] */
  long fallbacks;           /* outputs interpolated by the integrator's own GetDky */
} tsgi_dense;

struct tsg_sim {
  const tsg_model *m;
  tsg_sim_options o;
  tsgi_dyn *dyn;
  SUNContext ctx;
  int ny;        /* 2 nr + NAUDIT */
  N_Vector y;    /* integrator state at tn */
  N_Vector yout; /* state at the output time t */
  void *mem;     /* ARKODE ERKStep or CVODE memory (NULL for the fixed-step methods) */
  SUNMatrix J;
  SUNLinearSolver LS;
  tsgi_stiff *stiff;      /* bdf beyond the dense size: Krylov with a sparse preconditioner */
  N_Vector fk[5];         /* fixed-step stages and scratch */
  int fixed_fsal;         /* verlet: fk[0] = f(tn, y) */
  double t;               /* time of the output state */
  double tn;              /* time the integrator has reached */
  double *n, *nd, *ndd;   /* full-coordinate scratch of the right-hand side */
  double *n_out, *nd_out; /* full coordinates of the output state (read by const getters) */
  double *l0;             /* rest lengths set (ns) */
  double *l0_ctrl;        /* rest lengths from the controller at the last evaluation */
  double *l0_out;         /* rest lengths in force at the output state */
  double *l0_root;        /* the controller's rest lengths at the last event-function call */
  long root_ctrl_calls;   /* controller calls made by the event functions */
  double *ev_side;        /* per string: +δ taut, −δ slack at the last (re)start (events.c) */
  int ev_armed;           /* ev_side holds the sides of the current integrator start */
  int ev_strings_off;     /* an event storm: the string roots rest (tsgi_event_storm) */
  long storm_steps;       /* steps taken while they rested */
  double *fxyz, *fvel;    /* file-node scratch for the controller */
  tsg_controller_fn ctrl;
  void *ctrl_user;
  int ctrl_status; /* last non-zero return of the controller */
  int busy;        /* inside advance/step or the controller: re-entry is refused */
  long ctrl_calls;
  long rhs_evals, steps, failed, steps_base, failed_base, fixed_steps;
  double last_h;
  double max_bar_err, max_con_err, first_contact;
  int root_active;     /* events located (kept in checkpoints) */
  int nroot;           /* root functions (events.c) */
  int *root_info;      /* which fired at the last root return */
  long events;         /* switches located */
  int restart_pending; /* a root was returned beyond the output time: restart after it */
  int project_pending;
  tsg_status rhs_status;
  int bad_node;    /* node whose acceleration became non-finite */
  double bad_time; /* when */
  tsg_status failed_status;
  tsgi_dense dense;
  atomic_int interrupt; /* set by tsg_sim_interrupt (any thread, a signal handler) */
  char err[512];
  char solver_msg[384];
};

/* integrate.c */
void tsgi_sim_fail(tsg_sim *s, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
int tsgi_sim_rhs(double t, N_Vector yv, N_Vector ydv, void *data);
/// The controller's rest lengths at (t, n, nd) into @p out (ns): 0, or its non-zero
/// return (> 0 recoverable, < 0 stop; ctrl_status records it).
int tsgi_sim_controller(tsg_sim *s, double t, const double *n, const double *nd, double *out);
tsg_status tsgi_sim_check_step(tsg_sim *s, double t);
void tsgi_sim_project(tsg_sim *s);
void tsgi_sim_set_output(tsg_sim *s, double t);
tsg_status tsgi_sim_restart(tsg_sim *s, double t);
double tsgi_bar_drift(const tsg_model *m, const double *n, int *worst);
double tsgi_constraint_drift(const tsg_model *m, const double *n);
int tsgi_method_is_fixed(tsg_method m);

/* dense.c */
tsg_status tsgi_dense_alloc(tsg_sim *s);
void tsgi_dense_free(tsg_sim *s);
void tsgi_dense_restart(tsg_sim *s);
void tsgi_dense_capture(tsg_sim *s, double t, const double *y, const double *yd);
void tsgi_dense_before_step(tsg_sim *s);
void tsgi_dense_after_step(tsg_sim *s, double t_new, double t_valid);
int tsgi_dense_eval(const tsg_sim *s, double t, double *out);
/// Outputs that needed the integrator's own interpolation (tests).
long tsgi_sim_dense_fallbacks(const tsg_sim *s);

/* events.c */
int tsgi_event_count(const tsg_model *m);
int tsgi_event_roots(double t, N_Vector yv, double *g, void *data);
void tsgi_event_record(tsg_sim *s, double t, const int *info);
/// Whether the string roots rest after @p steps integrator steps: an event storm, where
/// the located events exceed one per TSGI_STORM_RATIO steps that ended on no root, plus
/// tsgi_event_grace.
int tsgi_event_storm(const tsg_sim *s, long steps);
#define TSGI_STORM_RATIO 8.0
/// The events a run may locate beyond one per TSGI_STORM_RATIO plain steps (20). Tests may
/// change it before creating a simulation; nothing else writes it.
extern long tsgi_event_grace;

/* stiff.c: bdf's Newton-Krylov solve with a sparse preconditioner (KLU) */
/// Memory bdf may take for its Jacobian (dense) or preconditioner (sparse), bytes (1e9);
/// bdf uses the dense Jacobian up to tsgi_bdf_dense_max_ny state entries (80). Tests and
/// benchmarks may change them before creating a simulation; nothing else writes them.
extern double tsgi_bdf_limit_bytes;
extern int tsgi_bdf_dense_max_ny;
/// Pattern, colouring and symbolic analysis for @p m; *bytes is the memory estimate
/// (also when TSG_ERR_TOO_LARGE is returned).
tsg_status tsgi_stiff_create(const tsg_model *m, tsgi_stiff **out, double *bytes);
void tsgi_stiff_destroy(tsgi_stiff **k);
void tsgi_stiff_restart(tsgi_stiff *k);
int tsgi_stiff_psetup(double t, N_Vector y, N_Vector fy, int jok, int *jcur, double gamma,
                      void *data);
int tsgi_stiff_psolve(double t, N_Vector y, N_Vector fy, N_Vector r, N_Vector z, double gamma,
                      double delta, int lr, void *data);
/// The stiffest string of a model as a damped oscillator μ x'' + c x' + k x (μ: the end
/// masses in series, a quarter of each bar at a node): its fastest root |λ| (1/s) and
/// damping ratio, and the fastest rate any string's motion has (an underdamped string's
/// ω, an overdamped one's slow root).
typedef struct {
  double fast, zeta, follow;
  int string; /* 0-based, -1 without strings */
} tsgi_stiffness;
tsgi_stiffness tsgi_stiffness_of(const tsg_model *m);
#define TSGI_AUTO_STEPS 5000.0 /* dp45 steps per simulated second held by stability */
#define TSGI_AUTO_RATIO 36.0   /* fastest root over the fastest motion to follow */
/// The method `auto` stands for on @p m with options @p o: TSG_METHOD_BDF or
/// TSG_METHOD_DP45 (docs/numerics.md §4.6).
tsg_method tsgi_auto_method(const tsg_model *m, const tsg_sim_options *o);
/// Colours (rhs per Jacobian block), nonzeros of the pattern, Jacobians evaluated.
int tsgi_stiff_colors(const tsgi_stiff *k);
long tsgi_stiff_nnz(const tsgi_stiff *k);
long tsgi_stiff_jac_evals(const tsgi_stiff *k);
/// Entry (row, col) of the last preconditioner Jacobian: ∂q̈/∂q, or ∂q̈/∂v with
/// @p velocity; 0 outside the pattern (tests).
double tsgi_stiff_entry(const tsgi_stiff *k, int row, int col, int velocity);

/* fixed.c */
tsg_status tsgi_fixed_alloc(tsg_sim *s);
void tsgi_fixed_free(tsg_sim *s);
tsg_status tsgi_fixed_advance(tsg_sim *s, double t);

#endif
