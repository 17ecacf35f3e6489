/* fuzz/fuzz.h: what the fuzz targets share.
 *
 * Every target is one file fuzz/fuzz_<name>.c defining
 *   static int fuzz_<name>(const uint8_t *data, size_t size)
 * followed by SHELLBD_FUZZ_ENTRY(<name>).  Compiled with
 * -DSHELLBD_FUZZ_LIBFUZZER (fuzz/run.sh) the entry is libFuzzer's
 * LLVMFuzzerTestOneInput; without it (tests/check_fuzz_regressions.c, an
 * ordinary `make check` program) it is shellbd_fuzz_<name>, so that every
 * stored input is replayed through exactly the code that was fuzzed.
 *
 * A target returns 0 for every input, good or bad: a parser that refuses
 * input is doing its job.  A broken promise of the API (a successful read
 * that does not validate, a round trip that changes a value) calls
 * fuzz_fail(), which aborts: libFuzzer records the input as a crash. */
#ifndef SHELLBD_FUZZ_H
#define SHELLBD_FUZZ_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

/* Reads of the network reader are refused above this many bytes of
 * estimated memory (SHELLBD_MEMORY_LIMIT, shellbd/resources.h), so that a
 * header claiming 10^8 beads is refused instead of allocated: libFuzzer's
 * own limit is 2 GB per allocation. */
#define FUZZ_MEMORY_LIMIT "268435456"

/* Once per process: sets SHELLBD_MEMORY_LIMIT. */
void fuzz_setup(void);

/* The input as a read-only stream over a private copy (so that a read past
 * the end is caught by AddressSanitizer); fclose frees nothing else: the
 * copy is released by fuzz_stream_close. */
typedef struct {
  FILE *stream;
  char *copy;
} fuzz_stream;
int fuzz_stream_open(fuzz_stream *s, const uint8_t *data, size_t size);
void fuzz_stream_close(fuzz_stream *s);

/* The input as a file with a path (readers that take a path): an anonymous
 * memory file, path "/proc/self/fd/N".  Returns 0 on success. */
typedef struct {
  int fd;
  char path[64];
} fuzz_file;
int fuzz_file_open(fuzz_file *f, const uint8_t *data, size_t size);
void fuzz_file_close(fuzz_file *f);

/* Aborts with a message on stderr (a broken API promise). */
void fuzz_fail(const char *target, const char *what)
    __attribute__((noreturn));

/* The regression replay calls these (tests/check_fuzz_regressions.c). */
int shellbd_fuzz_network(const uint8_t *data, size_t size);
int shellbd_fuzz_table(const uint8_t *data, size_t size);
int shellbd_fuzz_curves(const uint8_t *data, size_t size);
int shellbd_fuzz_meta(const uint8_t *data, size_t size);
int shellbd_fuzz_numbers(const uint8_t *data, size_t size);
int shellbd_fuzz_linescan(const uint8_t *data, size_t size);
int shellbd_fuzz_checkpoint(const uint8_t *data, size_t size);
int shellbd_fuzz_plan(const uint8_t *data, size_t size);
int shellbd_fuzz_manifest(const uint8_t *data, size_t size);

#ifdef SHELLBD_FUZZ_LIBFUZZER
#define SHELLBD_FUZZ_ENTRY(name)                                         \
  int LLVMFuzzerInitialize(int *argc, char ***argv);                     \
  int LLVMFuzzerInitialize(int *argc, char ***argv)                      \
  {                                                                      \
    (void) argc;                                                         \
    (void) argv;                                                         \
    fuzz_setup();                                                        \
    return 0;                                                            \
  }                                                                      \
  int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);          \
  int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)           \
  {                                                                      \
    return fuzz_##name(data, size);                                      \
  }
#else
#define SHELLBD_FUZZ_ENTRY(name)                                         \
  int shellbd_fuzz_##name(const uint8_t *data, size_t size)              \
  {                                                                      \
    return fuzz_##name(data, size);                                      \
  }
#endif

#endif
