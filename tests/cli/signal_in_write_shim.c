/* Test-only LD_PRELOAD library (tests/cli/interrupt.sh): raises SIGINT once, right after
   the first successful write(2) to an atomic writer's temporary file (a name with ".tmp-"),
   so that a Ctrl-C lands between writing the temporary and renaming it. It stands in for
   a fault-injection hook that the shipped fieldcal-cli would otherwise have to carry. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/types.h>
#include <unistd.h>

typedef ssize_t (*write_fn)(int, const void*, size_t);

static int raised;

ssize_t write(int fd, const void* buf, size_t count) {
  static write_fn real;
  if (!real) real = (write_fn)dlsym(RTLD_NEXT, "write");
  const ssize_t put = real(fd, buf, count);
  if (put > 0 && !raised) {
    char link[64], target[4096];
    snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
    const ssize_t len = readlink(link, target, sizeof target - 1);
    if (len > 0) {
      target[len] = '\0';
      if (strstr(target, ".tmp-")) {
        raised = 1;
        raise(SIGINT);
      }
    }
  }
  return put;
}
