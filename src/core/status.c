/* The status table's messages and the library version. */
#include "tsgflow.h"

const char *tsg_status_string(tsg_status status) {
  switch (status) {
#define TSG_X_CASE(name, value, msg)                                                               \
  case name:                                                                                       \
    return msg;
    TSG_STATUS_LIST(TSG_X_CASE)
#undef TSG_X_CASE
  }
  return "unknown status";
}

const char *tsg_version(void) {
  return TSG_VERSION_STRING;
}
