/* shellbd/output.h: atomic output files.
 *
 * Every file shellbd writes goes to a temporary file in the destination's
 * directory and is renamed into place only after every write, fflush and
 * fclose succeeded.  On any failure the temporary is removed and an existing
 * file at the destination is left untouched.  A symbolic link is followed
 * (the file it names is replaced, the link kept); a destination that exists
 * and is not a regular file (/dev/null, a FIFO) is written in place, since
 * a rename would replace the device node itself. */
#ifndef SHELLBD_OUTPUT_H
#define SHELLBD_OUTPUT_H

#include <stdio.h>
#include "shellbd/status.h"

typedef struct shellbd_output shellbd_output;

/* Opens a temporary beside path.  Returns NULL (and fills err) when the
 * directory is not writable, path is a directory, or memory runs out. */
shellbd_output *shellbd_output_open(const char *path, shellbd_error *err);
/* The stream to write to (owned by the output object). */
FILE *shellbd_output_stream(shellbd_output *out);
/* Flushes, closes and renames; frees out in every case.  Returns SHELLBD_EIO
 * (temporary removed) when a write error is detected at any point. */
int shellbd_output_commit(shellbd_output *out, shellbd_error *err);
/* Closes and removes the temporary; frees out.  NULL is a no-op. */
void shellbd_output_abort(shellbd_output *out);
/* The temporary's name, or NULL for a destination written in place; valid
 * until commit or abort.  For a program that removes its temporaries when
 * a signal stops it (the library installs no handler). */
const char *shellbd_output_temporary(const shellbd_output *out);

#endif
