/* potrace_peer.c - benchmark peer: times Debian libpotrace's potrace_trace()
 * alone on a PBM (P4) bitmap with potrace's default parameters, and reports
 * the number of paths and curve segments (a corner counts as one segment, as
 * potrace counts them).
 * Build: cc -O2 potrace_peer.c -lpotrace -o potrace_peer
 * Usage: potrace_peer FILE.pbm REPS [ALPHAMAX OPTTOLERANCE]
 *        -> one JSON line on stdout (OPTTOLERANCE 0 turns opticurve off). */
#include <potracelib.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double nowMs(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

/* CPU time of this process: robust when the machine is loaded. */
static double cpuMs(void) {
  struct timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

static int cmpd(const void* a, const void* b) {
  double x = *(const double*)a, y = *(const double*)b;
  return x < y ? -1 : x > y;
}

int main(int argc, char** argv) {
  if (argc != 3 && argc != 5) {
    fprintf(stderr, "usage: potrace_peer FILE.pbm REPS [ALPHAMAX OPTTOLERANCE]\n");
    return 2;
  }
  FILE* f = fopen(argv[1], "rb");
  if (!f) {
    perror(argv[1]);
    return 2;
  }
  int w, h;
  if (fscanf(f, "P4 %d %d", &w, &h) != 2 || w <= 0 || h <= 0) {
    fprintf(stderr, "%s: not a P4 PBM\n", argv[1]);
    return 2;
  }
  fgetc(f);
  size_t rowBytes = (size_t)(w + 7) / 8;
  unsigned char* raw = malloc(rowBytes * h);
  if (fread(raw, 1, rowBytes * h, f) != rowBytes * h) {
    fprintf(stderr, "truncated\n");
    return 2;
  }
  fclose(f);
  /* potrace bitmaps: words of potrace_word, most significant bit leftmost,
   * row y at map + y*dy, y = 0 the bottom row (as potrace's own reader). */
  int bpw = (int)(8 * sizeof(potrace_word));
  int dy = (w + bpw - 1) / bpw;
  potrace_word* map = calloc((size_t)dy * h, sizeof(potrace_word));
  for (int y = 0; y < h; ++y) {
    potrace_word* row = map + (size_t)(h - 1 - y) * dy;
    for (int x = 0; x < w; ++x)
      if (raw[(size_t)y * rowBytes + x / 8] & (0x80 >> (x & 7)))
        row[x / bpw] |= ((potrace_word)1) << (bpw - 1 - (x % bpw));
  }
  potrace_bitmap_t bm = {w, h, dy, map};
  potrace_param_t* param = potrace_param_default();
  if (argc == 5) {
    param->alphamax = atof(argv[3]);
    param->opttolerance = atof(argv[4]);
    param->opticurve = param->opttolerance > 0;
  }
  int reps = atoi(argv[2]);
  if (reps < 1) reps = 1;
  double* ms = malloc(sizeof(double) * reps);
  double* cpu = malloc(sizeof(double) * reps);
  long paths = 0, segments = 0;
  for (int r = 0; r < reps; ++r) {
    double t0 = nowMs(), c0 = cpuMs();
    potrace_state_t* st = potrace_trace(param, &bm);
    ms[r] = nowMs() - t0;
    cpu[r] = cpuMs() - c0;
    if (!st || st->status != POTRACE_STATUS_OK) {
      fprintf(stderr, "potrace_trace failed\n");
      return 1;
    }
    paths = segments = 0;
    for (potrace_path_t* p = st->plist; p; p = p->next) {
      ++paths;
      segments += p->curve.n;
    }
    potrace_state_free(st);
  }
  qsort(ms, reps, sizeof(double), cmpd);
  qsort(cpu, reps, sizeof(double), cmpd);
  printf(
      "{\"ms\":%.3f,\"minMs\":%.3f,\"cpuMs\":%.3f,\"paths\":%ld,\"segments\":%ld,"
      "\"width\":%d,\"height\":%d}\n",
      ms[reps / 2], ms[0], cpu[reps / 2], paths, segments, w, h);
  potrace_param_free(param);
  free(ms);
  free(cpu);
  free(map);
  free(raw);
  return 0;
}
