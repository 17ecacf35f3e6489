/* verify/workdir.h: the work directory of a resumable verification group.
 *
 * A group whose tasks take CPU hours keeps each finished task's numbers in
 * a directory, so that a stopped run goes on where it was and
 * verify/partial.sh can archive the finished part (plan.txt and result-*
 * files, keyed by the program's fingerprint).  The directory holds
 * plan.txt, the text that says what its tasks compute (shells, tensions,
 * solver parameters); a directory whose plan is another's is refused, so
 * that results of two studies never mix.  Result files are written whole
 * (a temporary file renamed) as "key,count,v1,..,vn" lines with every
 * number in %.17g, so that a value read back is the value computed. */
#ifndef SHELLBD_VERIFY_WORKDIR_H
#define SHELLBD_VERIFY_WORKDIR_H

#include <stddef.h>
#include <stdio.h>

/* The whole of a small file in buf (NUL-terminated); 0, -1 if absent, -2
 * if unreadable or larger than the buffer. */
int verify_workdir_slurp(const char *path, char *buf, size_t size);

/* Two plans are the same study when their lines other than comments ('#'
 * lines: prose) are the same. */
int verify_workdir_same_plan(const char *a, const char *b);

/* Make dir and its plan.txt holding plan, or check that the plan there is
 * this one.  0, or -1 with a message in msg. */
int verify_workdir_open(const char *dir, const char *plan, char *msg,
                        size_t size);

/* A result file written whole: verify_workdir_create opens this process's
 * temporary file beside path (its name in tmp, tmp_size >= strlen(path) +
 * 32), verify_workdir_commit closes it and renames it to path, so that a
 * reader sees the whole file or none.  NULL or -1 with a message in msg
 * (commit removes the temporary file then). */
FILE *verify_workdir_create(const char *path, char *tmp, size_t tmp_size,
                            char *msg, size_t size);
int verify_workdir_commit(FILE *f, const char *tmp, const char *path,
                          char *msg, size_t size);

/* "key,n,v1,..,vn\n": doubles in %.17g, or 0/1 flags. */
void verify_workdir_put_values(FILE *f, const char *key, const double *v,
                               size_t n);
void verify_workdir_put_flags(FILE *f, const char *key, const int *v,
                              size_t n);

/* The part of such a line after "key,": n must be want; into d (doubles)
 * or, when d is NULL, into flags (each 0 or 1).  0, or -1 if malformed. */
int verify_workdir_get_values(char *rest, size_t want, double *d, int *flags);

#endif
