/* A host program in plain C: loads a calibration through the C API and corrects the
 * x,y,z triples read from stdin, printing them with round-trip precision. */
#include <fieldcal/fieldcal.h>

#include <stdio.h>

int main(int argc, char** argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: correct_points CAL.json < points\n");
    return 2;
  }
  char err[512];
  fieldcal_corrector* c = fieldcal_open(argv[1], err, sizeof err);
  if (!c) {
    fprintf(stderr, "fieldcal_open failed: %s\n", err);
    return 1;
  }
  double in[3], out[3];
  while (scanf("%lf,%lf,%lf", &in[0], &in[1], &in[2]) == 3) {
    if (fieldcal_correct(c, in, out) != 0) {
      fprintf(stderr, "fieldcal_correct failed\n");
      fieldcal_close(c);
      return 1;
    }
    printf("%.17g,%.17g,%.17g\n", out[0], out[1], out[2]);
  }
  fieldcal_close(c);
  return 0;
}
