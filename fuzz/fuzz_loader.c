/* libFuzzer target: bytes as a model file for tsg_model_load().
 *
 * The loader reads files only (there is no in-memory entry point), so each input is
 * written to a scratch directory made once per process and loaded as in.yaml; an input
 * whose first non-blank byte is '{' or '[' is loaded as in.json too (JSON mode).
 *
 * Contracts checked (a violation aborts): a failed load returns NULL and one line of
 * text with "error: "; a loaded model is finalised, its getters work, and it survives
 * a tsg_model_save() -> tsg_model_load() round trip unchanged (sizes, node positions,
 * rest lengths, simulation options, bit for bit). A loaded model is then simulated
 * for a few bounded steps (fuzz_common.h) and run as `tsgflow run` runs it, its output
 * files written, read back and resumed (fuzz_run.h), bounded the same way.
 */
#include "fuzz_common.h"
#include "fuzz_run.h"

#include <stdint.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int write_file(const char *path, const uint8_t *data, size_t size) {
  FILE *f = fopen(path, "wb");
  if (!f) return -1;
  size_t put = size ? fwrite(data, 1, size, f) : 0;
  int bad = put != size;
  bad |= fclose(f) != 0;
  return bad ? -1 : 0;
}

static int same_options(const tsg_sim_options *a, const tsg_sim_options *b) {
  return !memcmp(&a->t_end, &b->t_end, sizeof a->t_end) &&
         !memcmp(&a->output_dt, &b->output_dt, sizeof a->output_dt) && a->method == b->method &&
         !memcmp(&a->rtol, &b->rtol, sizeof a->rtol) &&
         !memcmp(&a->atol, &b->atol, sizeof a->atol) && a->solver == b->solver &&
         a->project == b->project && a->max_steps == b->max_steps &&
         !memcmp(&a->min_step, &b->min_step, sizeof a->min_step) &&
         !memcmp(&a->max_drift, &b->max_drift, sizeof a->max_drift);
}

static int same_info(const tsg_model_info *a, const tsg_model_info *b) {
  return a->nodes == b->nodes && a->bars == b->bars && a->strings == b->strings &&
         a->constraints == b->constraints && a->bar_end_nodes == b->bar_end_nodes &&
         a->constraint_rows == b->constraint_rows && a->dof == b->dof &&
         a->coordinates == b->coordinates;
}

/* Getters of a loaded model; the save/load round trip. */
static void check_model(const tsg_model *m) {
  tsg_model_info info, info2;
  FUZZ_ASSERT(FUZZ_STATUS(tsg_model_get_info(m, &info)) == TSG_OK);
  FUZZ_ASSERT(info.bars > 0 && info.nodes > 0 && info.bar_end_nodes == 2 * info.bars);
  size_t nn = 3 * (size_t)info.nodes, ns = (size_t)info.strings + 1;
  double *xyz = calloc(nn, sizeof(double)), *xyz2 = calloc(nn, sizeof(double));
  double *l0 = calloc(ns, sizeof(double)), *l02 = calloc(ns, sizeof(double));
  int *bn = calloc(2 * (size_t)info.bars, sizeof(int)), *sn = calloc(2 * ns, sizeof(int));
  if (xyz && xyz2 && l0 && l02 && bn && sn) {
    FUZZ_ASSERT(FUZZ_STATUS(tsg_model_get_nodes(m, xyz)) == TSG_OK);
    FUZZ_ASSERT(FUZZ_STATUS(tsg_model_get_rest_lengths(m, l0)) == TSG_OK);
    FUZZ_ASSERT(FUZZ_STATUS(tsg_model_get_topology(m, bn, sn)) == TSG_OK);
    for (int k = 0; k < 2 * info.bars; k++)
      FUZZ_ASSERT(bn[k] >= 1 && bn[k] <= info.nodes);
    for (int k = 0; k < 2 * info.strings; k++)
      FUZZ_ASSERT(sn[k] >= 1 && sn[k] <= info.nodes);
    for (int k = 0; k < info.strings; k++)
      FUZZ_ASSERT(l0[k] > 0);

    char rt[4200], err[1024];
    fuzz_path(rt, sizeof rt, "rt.yaml");
    tsg_status st = FUZZ_STATUS(tsg_model_save(m, rt, err, sizeof err));
    if (st) {
      fprintf(stderr, "fuzz_loader: tsg_model_save failed: %s\n", err);
      FUZZ_ASSERT(0 && "tsg_model_save of a loaded model failed");
    }
    tsg_model *m2 = NULL;
    st = FUZZ_STATUS(tsg_model_load(rt, &m2, err, sizeof err));
    if (st) {
      fprintf(stderr, "fuzz_loader: the saved model does not load back: %s\n", err);
      FUZZ_ASSERT(0 && "round trip: tsg_model_load of tsg_model_save's file failed");
    }
    tsg_sim_options o1, o2;
    FUZZ_STATUS(tsg_model_sim_options(m, &o1));
    FUZZ_STATUS(tsg_model_sim_options(m2, &o2));
    FUZZ_ASSERT(FUZZ_STATUS(tsg_model_get_info(m2, &info2)) == TSG_OK);
    FUZZ_ASSERT(same_info(&info, &info2));
    FUZZ_ASSERT(FUZZ_STATUS(tsg_model_get_nodes(m2, xyz2)) == TSG_OK);
    FUZZ_ASSERT(!memcmp(xyz, xyz2, nn * sizeof(double)));
    FUZZ_ASSERT(FUZZ_STATUS(tsg_model_get_rest_lengths(m2, l02)) == TSG_OK);
    FUZZ_ASSERT(!memcmp(l0, l02, (size_t)info.strings * sizeof(double)));
    FUZZ_ASSERT(same_options(&o1, &o2));
    tsg_model_destroy(&m2);
  }
  free(xyz);
  free(xyz2);
  free(l0);
  free(l02);
  free(bn);
  free(sn);
}

static void load_one(const char *name, const uint8_t *data, size_t size) {
  char path[4200], err[1024];
  fuzz_path(path, sizeof path, name);
  if (write_file(path, data, size)) {
    perror("fuzz_loader: cannot write the input file");
    abort();
  }
  /* now and then a tiny buffer: messages must be truncated, not overflowed */
  size_t err_size = size % 16 == 7 ? 5 : sizeof err;
  memset(err, 'x', sizeof err);
  tsg_model *m = (tsg_model *)&m; /* must be reset to NULL on failure */
  tsg_status st = FUZZ_STATUS(tsg_model_load(path, &m, err, err_size));
  FUZZ_ASSERT(memchr(err, 0, err_size) != NULL);
  if (err_size == sizeof err) fuzz_check_message(err);
  if (st) {
    FUZZ_ASSERT(m == NULL);
    FUZZ_ASSERT(err[0] != 0);
    if (err_size == sizeof err) FUZZ_ASSERT(strstr(err, "error: ") != NULL);
    return;
  }
  FUZZ_ASSERT(m != NULL);
  check_model(m);
  tsg_sim_options o;
  FUZZ_ASSERT(FUZZ_STATUS(tsg_model_sim_options(m, &o)) == TSG_OK);
  fuzz_simulate(m, o);
  fuzz_run(m, data, size);
  tsg_model_destroy(&m);
  FUZZ_ASSERT(m == NULL);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  load_one("in.yaml", data, size);
  size_t i = 0;
  while (i < size && (data[i] == ' ' || data[i] == '\t' || data[i] == '\n' || data[i] == '\r'))
    i++;
  if (i < size && (data[i] == '{' || data[i] == '[')) load_one("in.json", data, size);
  return 0;
}
