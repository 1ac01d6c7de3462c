/* wrap720_check.c: camtorque.c's reductions to [0, 720) against fmod's, bit for bit, on
 * angles of every scale and at the multiples of 720 (tests/test_ccore.py compiles it with
 * the core's camtorque.c included, its static functions in scope).  Prints the count of
 * angles tried and of mismatches. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "camtorque.c"

static double by_fmod(double x) {
  x = fmod(x, 720.0);
  return x < 0 ? x + 720.0 : x;
}

static int same(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

int main(void) {
  long tried = 0, bad = 0;
  unsigned long long s = 88172645463325252ull;        /* xorshift: fixed, portable */
  for (int k = -4000; k <= 4000; k++) {                /* the multiples and next to them */
    double m = 720.0 * k;
    double xs[] = {m, nextafter(m, -INFINITY), nextafter(m, INFINITY), m - 1e-9, m + 1e-9};
    for (int j = 0; j < 5; j++, tried++) {
      double x = xs[j];
      bad += !same(wrap720(x), by_fmod(x));
      if (x > -720.0 && x < 1440.0) bad += !same(wrap720_near(x), by_fmod(x));
    }
  }
  for (long i = 0; i < 4000000; i++, tried++) {        /* every scale, either sign */
    s ^= s << 13; s ^= s >> 7; s ^= s << 17;
    double u = (double)(s >> 11) / 9007199254740992.0;  /* [0, 1) */
    double x = (u - 0.5) * pow(10.0, (double)(i % 16) - 2.0);
    bad += !same(wrap720(x), by_fmod(x));
    if (x > -720.0 && x < 1440.0) bad += !same(wrap720_near(x), by_fmod(x));
  }
  double odd[] = {0.0, -0.0, 1e12, -1e12, 1e300, -1e300, INFINITY, -INFINITY, NAN};
  for (int j = 0; j < 9; j++, tried++) {
    double a = wrap720(odd[j]), b = by_fmod(odd[j]);
    bad += !(same(a, b) || (isnan(a) && isnan(b)));
  }
  printf("%ld %ld\n", tried, bad);
  return 0;
}
