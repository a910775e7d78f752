/* Thread model (tsgflow.h): separate simulations of one shared model run in separate
 * threads at once and give bit for bit the results of a serial run. Built twice: as a
 * normal test and, where the compiler supports it, with ThreadSanitizer against a
 * TSan-instrumented build of the library (tests/integration/CMakeLists.txt,
 * integration_test_threads_tsan), which fails on any data race. */
#include <pthread.h>
#include <string.h>
#include <time.h>

#include "tsg_test.h"
#include "tsgflow.h"

typedef struct {
  const tsg_model *m;
  tsg_method method;
  double xyz[18];
  double tension[9];
  tsg_status st;
} job;

static void *run(void *arg) {
  job *j = arg;
  tsg_sim_options o;
  tsg_model_sim_options(j->m, &o);
  o.method = j->method;
  o.fixed_step = 1e-3;
  tsg_sim *s = NULL;
  j->st = tsg_sim_create(j->m, &o, &s, NULL, 0);
  for (int k = 1; k <= 20 && !j->st; k++)
    j->st = tsg_sim_advance(s, 0.01 * k);
  if (!j->st) j->st = tsg_sim_get_state(s, j->xyz, NULL);
  if (!j->st) j->st = tsg_sim_get_tensions(s, j->tension);
  tsg_sim_destroy(&s);
  return NULL;
}

static void two_threads_match_serial(void) {
  tsg_model *m = NULL;
  char err[512];
  CHECK_OK(tsg_model_load(TSG_SOURCE_DIR "/tests/cli/data/prism_water.yaml", &m, err, sizeof err));
  if (!m) return;
  const tsg_method methods[2] = {TSG_METHOD_DP45, TSG_METHOD_BDF};
  job serial[2], par[2];
  for (int k = 0; k < 2; k++) {
    serial[k] = (job){m, methods[k], {0}, {0}, TSG_OK};
    par[k] = serial[k];
    run(&serial[k]);
    CHECK_OK(serial[k].st);
  }
  pthread_t th[2];
  for (int k = 0; k < 2; k++)
    CHECK(pthread_create(&th[k], NULL, run, &par[k]) == 0);
  for (int k = 0; k < 2; k++)
    pthread_join(th[k], NULL);
  for (int k = 0; k < 2; k++) {
    CHECK_OK(par[k].st);
    CHECK(memcmp(par[k].xyz, serial[k].xyz, sizeof par[k].xyz) == 0);
    CHECK(memcmp(par[k].tension, serial[k].tension, sizeof par[k].tension) == 0);
  }
  tsg_model_destroy(&m);
}

static void *interrupter(void *arg) {
  struct timespec ts = {0, 2000000};
  nanosleep(&ts, NULL);
  tsg_sim_interrupt(arg);
  return NULL;
}

/* tsg_sim_interrupt() from another thread: the advance stops (or had finished), the state
 * stays consistent and advancing goes on afterwards. */
static void interrupt_from_another_thread(void) {
  tsg_model *m = NULL;
  char err[512];
  CHECK_OK(tsg_model_load(TSG_SOURCE_DIR "/tests/cli/data/prism_water.yaml", &m, err, sizeof err));
  tsg_sim *s = NULL;
  if (m) CHECK_OK(tsg_sim_create(m, NULL, &s, err, sizeof err));
  if (!s) return;
  pthread_t th;
  CHECK(pthread_create(&th, NULL, interrupter, s) == 0);
  tsg_status st = tsg_sim_advance(s, 20.0);
  pthread_join(th, NULL);
  CHECK(st == TSG_OK || st == TSG_ERR_INTERRUPTED);
  CHECK_OK(tsg_sim_advance(s, 20.0)); /* the request was consumed */
  CHECK(tsg_sim_time(s) == 20.0);
  tsg_sim_destroy(&s);
  tsg_model_destroy(&m);
}

int main(void) {
  RUN(two_threads_match_serial);
  RUN(interrupt_from_another_thread);
  return TSG_TEST_DONE();
}
