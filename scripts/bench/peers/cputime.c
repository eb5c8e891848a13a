/* cputime.c - runs a command and prints its CPU time (user + sys, from
 * wait4's rusage, microsecond resolution) as "WTCPU <ms>" on stderr; the
 * command's own stdout/stderr pass through. Benchmark helper: on a loaded
 * machine CPU time compares processes more fairly than wall time.
 * Build: cc -O2 cputime.c -o cputime     Usage: cputime CMD [ARGS...] */
#include <stdio.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

int main(int argc, char** argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: cputime CMD [ARGS...]\n");
    return 2;
  }
  pid_t pid = fork();
  if (pid < 0) {
    perror("fork");
    return 2;
  }
  if (pid == 0) {
    execvp(argv[1], argv + 1);
    perror(argv[1]);
    _exit(127);
  }
  int status = 0;
  struct rusage ru;
  if (wait4(pid, &status, 0, &ru) < 0) {
    perror("wait4");
    return 2;
  }
  double ms = (ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) * 1e3 +
              (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) / 1e3;
  fprintf(stderr, "WTCPU %.3f\n", ms);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}
