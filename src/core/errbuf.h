/* One-line error messages into a caller's buffer (the library never prints). */
#ifndef TSG_ERRBUF_H
#define TSG_ERRBUF_H

#include <stddef.h>

#include "tsgflow.h"

/// Format a message into @p err (may be NULL, or @p err_size 0) and return @p st.
tsg_status tsgi_errf(char *err, size_t err_size, tsg_status st, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

#endif
