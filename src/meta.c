/* meta.c: ordered key = value metadata (shellbd/meta.h). */
#include <ctype.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "shellbd/meta.h"

struct shellbd_meta {
  size_t count, capacity;
  char **keys;
  char **values;
};

shellbd_meta *shellbd_meta_alloc(void)
{
  return calloc(1, sizeof(shellbd_meta));
}

void shellbd_meta_free(shellbd_meta *meta)
{
  if (meta == NULL)
    return;
  for (size_t i = 0; i < meta->count; i++) {
    free(meta->keys[i]);
    free(meta->values[i]);
  }
  free(meta->keys);
  free(meta->values);
  free(meta);
}

shellbd_meta *shellbd_meta_clone(const shellbd_meta *meta)
{
  shellbd_meta *copy = shellbd_meta_alloc();
  if (copy == NULL)
    return NULL;
  for (size_t i = 0; meta != NULL && i < meta->count; i++) {
    if (shellbd_meta_set(copy, meta->keys[i], meta->values[i]) != SHELLBD_OK) {
      shellbd_meta_free(copy);
      return NULL;
    }
  }
  return copy;
}

static int valid_key(const char *key)
{
  if (key == NULL || *key == '\0')
    return 0;
  for (const char *p = key; *p != '\0'; p++)
    if (isspace((unsigned char) *p) || *p == '=' || *p == '#')
      return 0;
  return 1;
}

static char *copy_string(const char *s)
{
  size_t n = strlen(s) + 1;
  char *c = malloc(n);
  if (c != NULL)
    memcpy(c, s, n);
  return c;
}

int shellbd_meta_set(shellbd_meta *meta, const char *key, const char *value)
{
  if (meta == NULL || !valid_key(key) || value == NULL
      || strpbrk(value, "\r\n") != NULL)
    return SHELLBD_EINVAL;
  char *new_value = copy_string(value);
  if (new_value == NULL)
    return SHELLBD_ENOMEM;
  for (size_t i = 0; i < meta->count; i++) {
    if (strcmp(meta->keys[i], key) == 0) {
      free(meta->values[i]);
      meta->values[i] = new_value;
      return SHELLBD_OK;
    }
  }
  if (meta->count == meta->capacity) {
    size_t capacity = meta->capacity ? 2 * meta->capacity : 16;
    char **keys = realloc(meta->keys, capacity * sizeof *keys);
    if (keys == NULL) {
      free(new_value);
      return SHELLBD_ENOMEM;
    }
    meta->keys = keys;
    char **values = realloc(meta->values, capacity * sizeof *values);
    if (values == NULL) {
      free(new_value);
      return SHELLBD_ENOMEM;
    }
    meta->values = values;
    meta->capacity = capacity;
  }
  char *new_key = copy_string(key);
  if (new_key == NULL) {
    free(new_value);
    return SHELLBD_ENOMEM;
  }
  meta->keys[meta->count] = new_key;
  meta->values[meta->count] = new_value;
  meta->count++;
  return SHELLBD_OK;
}

int shellbd_meta_setf(shellbd_meta *meta, const char *key, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  int n = vsnprintf(NULL, 0, fmt, ap);
  va_end(ap);
  if (n < 0)
    return SHELLBD_EINVAL;
  char *buffer = malloc((size_t) n + 1);
  if (buffer == NULL)
    return SHELLBD_ENOMEM;
  va_start(ap, fmt);
  vsnprintf(buffer, (size_t) n + 1, fmt, ap);
  va_end(ap);
  int status = shellbd_meta_set(meta, key, buffer);
  free(buffer);
  return status;
}

int shellbd_meta_set_double(shellbd_meta *meta, const char *key, double value)
{
  return shellbd_meta_setf(meta, key, "%.17g", value);
}

const char *shellbd_meta_get(const shellbd_meta *meta, const char *key)
{
  for (size_t i = 0; meta != NULL && key != NULL && i < meta->count; i++)
    if (strcmp(meta->keys[i], key) == 0)
      return meta->values[i];
  return NULL;
}

size_t shellbd_meta_count(const shellbd_meta *meta)
{
  return meta == NULL ? 0 : meta->count;
}

const char *shellbd_meta_key(const shellbd_meta *meta, size_t index)
{
  return (meta == NULL || index >= meta->count) ? NULL : meta->keys[index];
}

const char *shellbd_meta_value(const shellbd_meta *meta, size_t index)
{
  return (meta == NULL || index >= meta->count) ? NULL : meta->values[index];
}

int shellbd_meta_write(FILE *stream, const shellbd_meta *meta,
                       const char *prefix)
{
  for (size_t i = 0; meta != NULL && i < meta->count; i++)
    if (fprintf(stream, "%s%s = %s\n", prefix ? prefix : "", meta->keys[i],
                meta->values[i]) < 0)
      return SHELLBD_EIO;
  return SHELLBD_OK;
}

int shellbd_meta_parse_line(shellbd_meta *meta, const char *line)
{
  const char *eq = strchr(line, '=');
  if (eq == NULL)
    return SHELLBD_EFORMAT;
  const char *key_begin = line;
  while (key_begin < eq && isspace((unsigned char) *key_begin))
    key_begin++;
  const char *key_end = eq;
  while (key_end > key_begin && isspace((unsigned char) key_end[-1]))
    key_end--;
  const char *value_begin = eq + 1;
  while (*value_begin == ' ' || *value_begin == '\t')
    value_begin++;
  const char *value_end = value_begin + strlen(value_begin);
  while (value_end > value_begin && isspace((unsigned char) value_end[-1]))
    value_end--;
  size_t key_len = (size_t) (key_end - key_begin);
  size_t value_len = (size_t) (value_end - value_begin);
  char *buffer = malloc(key_len + value_len + 2);
  if (buffer == NULL)
    return SHELLBD_ENOMEM;
  memcpy(buffer, key_begin, key_len);
  buffer[key_len] = '\0';
  char *value = buffer + key_len + 1;
  memcpy(value, value_begin, value_len);
  value[value_len] = '\0';
  int status = valid_key(buffer) ? shellbd_meta_set(meta, buffer, value)
                                 : SHELLBD_EFORMAT;
  free(buffer);
  return status;
}
