/* fuzz/fuzz_meta.c: the metadata line parser (shellbd_meta_parse_line),
 * which reads the network header, the CSV headers and the sweep plan.
 * Each input line is parsed into one metadata set.
 *
 * Promises checked: every stored key is valid (no blank, '=' or '#') and
 * looks up; writing the set ("key = value" lines) and parsing that again
 * gives the same entries in the same order. */
#define _GNU_SOURCE
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz.h"
#include "shellbd.h"

static void same_meta(const shellbd_meta *a, const shellbd_meta *b)
{
  if (shellbd_meta_count(a) != shellbd_meta_count(b))
    fuzz_fail("meta", "round trip changed the number of entries");
  for (size_t k = 0; k < shellbd_meta_count(a); k++)
    if (strcmp(shellbd_meta_key(a, k), shellbd_meta_key(b, k)) != 0
        || strcmp(shellbd_meta_value(a, k), shellbd_meta_value(b, k)) != 0)
      fuzz_fail("meta", "round trip changed an entry");
}

static int fuzz_meta(const uint8_t *data, size_t size)
{
  char *text = malloc(size + 1);
  shellbd_meta *m = shellbd_meta_alloc(), *again = shellbd_meta_alloc();
  if (text == NULL || m == NULL || again == NULL)
    goto done;
  memcpy(text, data, size);
  text[size] = '\0';
  /* lines end at '\n' or at a NUL byte, as getline and strlen see them */
  for (char *line = text; line < text + size;) {
    char *end = line;
    while (end < text + size && *end != '\n' && *end != '\0')
      end++;
    char saved = *end;
    *end = '\0';
    (void) shellbd_meta_parse_line(m, line);
    *end = saved;
    line = end + 1;
  }
  for (size_t k = 0; k < shellbd_meta_count(m); k++) {
    const char *key = shellbd_meta_key(m, k);
    if (*key == '\0')
      fuzz_fail("meta", "an empty key");
    for (const char *p = key; *p; p++)
      if (isspace((unsigned char) *p) || *p == '=' || *p == '#')
        fuzz_fail("meta", "an invalid key was stored");
    if (shellbd_meta_get(m, key) != shellbd_meta_value(m, k))
      fuzz_fail("meta", "a key does not look up its own value");
  }
  char *written = NULL;
  size_t length = 0;
  FILE *out = open_memstream(&written, &length);
  if (out == NULL)
    goto done;
  int status = shellbd_meta_write(out, m, "");
  fclose(out);
  if (status == SHELLBD_OK) {
    for (char *line = written; *line != '\0';) {
      char *end = strchr(line, '\n');
      if (end != NULL)
        *end = '\0';
      if (shellbd_meta_parse_line(again, line) != SHELLBD_OK)
        fuzz_fail("meta", "a written line does not parse");
      if (end == NULL)
        break;
      line = end + 1;
    }
    same_meta(m, again);
  }
  free(written);
done:
  shellbd_meta_free(again);
  shellbd_meta_free(m);
  free(text);
  return 0;
}

SHELLBD_FUZZ_ENTRY(meta)
