/* sundials_compat.h: the SUNDIALS 6.x / 7.x differences src/zerot/ meets,
 * in one place (private header, included by the zerot package only).
 *
 *   - SUNContext_Create takes a communicator: NULL in 6.x, SUN_COMM_NULL in
 *     7.x (a SUNComm, an int without MPI).
 *   - The real and boolean types: realtype/booleantype (6.x; 7.x removed
 *     them), sunrealtype/sunbooleantype (7.x; late 6.x has both).
 *   - Error messages: 6.x prints through a handler per solver memory
 *     (CVodeSetErrHandlerFn, KINSetErrHandlerFn, KINSetInfoHandlerFn);
 *     7.x removed those and keeps a stack of handlers on the context
 *     (SUNContext_ClearErrHandlers / SUNContext_PushErrHandler).  The
 *     library must never print, so every message is captured into a
 *     shellbd_sun_log instead and quoted in the shellbd_error. */
#ifndef SHELLBD_SUNDIALS_COMPAT_H
#define SHELLBD_SUNDIALS_COMPAT_H

#include <stdio.h>

#include <sundials/sundials_config.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_types.h>
#include <cvode/cvode.h>
#include <kinsol/kinsol.h>

#if SUNDIALS_VERSION_MAJOR >= 7
typedef sunrealtype shellbd_sunreal;
typedef sunbooleantype shellbd_sunbool;
#define SHELLBD_SUN_COMM_NULL SUN_COMM_NULL
#else
typedef realtype shellbd_sunreal;
typedef booleantype shellbd_sunbool;
#define SHELLBD_SUN_COMM_NULL NULL
#endif

/* The last message a SUNDIALS module reported. */
typedef struct {
  char message[256];
} shellbd_sun_log;

static inline int shellbd_sun_context_create(SUNContext *ctx)
{
  return SUNContext_Create(SHELLBD_SUN_COMM_NULL, ctx);
}

#if SUNDIALS_VERSION_MAJOR >= 7

static inline void shellbd_sun_err_handler(int line, const char *func,
                                           const char *file, const char *msg,
                                           SUNErrCode code, void *data,
                                           SUNContext ctx)
{
  (void) line;
  (void) file;
  (void) ctx;
  shellbd_sun_log *log = data;
  snprintf(log->message, sizeof log->message, "%s: %s (code %d)",
           func != NULL ? func : "?", msg != NULL ? msg : "", (int) code);
}

/* Replaces the default handler (which prints) by the capture. */
static inline int shellbd_sun_capture_context(SUNContext ctx,
                                              shellbd_sun_log *log)
{
  if (SUNContext_ClearErrHandlers(ctx) != SUN_SUCCESS)
    return -1;
  return SUNContext_PushErrHandler(ctx, shellbd_sun_err_handler, log) ==
                 SUN_SUCCESS
             ? 0
             : -1;
}
static inline int shellbd_sun_capture_cvode(void *mem, shellbd_sun_log *log)
{
  (void) mem;
  (void) log;
  return 0;
}
static inline int shellbd_sun_capture_kinsol(void *mem, shellbd_sun_log *log)
{
  (void) mem;
  (void) log;
  return 0;
}

#else /* SUNDIALS 6.x */

static inline void shellbd_sun_err_handler(int code, const char *module,
                                           const char *function, char *msg,
                                           void *data)
{
  shellbd_sun_log *log = data;
  snprintf(log->message, sizeof log->message, "%s %s: %s (code %d)",
           module != NULL ? module : "?", function != NULL ? function : "?",
           msg != NULL ? msg : "", code);
}

static inline void shellbd_sun_info_handler(const char *module,
                                            const char *function, char *msg,
                                            void *data)
{
  (void) module;
  (void) function;
  (void) msg;
  (void) data;
}

static inline int shellbd_sun_capture_context(SUNContext ctx,
                                              shellbd_sun_log *log)
{
  (void) ctx;
  (void) log;
  return 0;
}
static inline int shellbd_sun_capture_cvode(void *mem, shellbd_sun_log *log)
{
  return CVodeSetErrHandlerFn(mem, shellbd_sun_err_handler, log) == CV_SUCCESS
             ? 0
             : -1;
}
static inline int shellbd_sun_capture_kinsol(void *mem, shellbd_sun_log *log)
{
  if (KINSetErrHandlerFn(mem, shellbd_sun_err_handler, log) != KIN_SUCCESS)
    return -1;
  return KINSetInfoHandlerFn(mem, shellbd_sun_info_handler, log) ==
                 KIN_SUCCESS
             ? 0
             : -1;
}

#endif

/* KLU's extraction of L and U for the index type SUNDIALS was built with
 * (sunlinsol_klu.h maps the other KLU functions the same way). */
#if defined(SUNDIALS_INT64_T)
#define shellbd_klu_extract klu_l_extract
#else
#define shellbd_klu_extract klu_extract
#endif

#endif
