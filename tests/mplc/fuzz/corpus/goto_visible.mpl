// goto in singular control (backwards, forwards, out of loops, into a block, within one arm
// of a plural if), visible and singular storage.
visible int counter = 5;
visible double samples[3];
singular int twice(singular int x) { return 2 * x; }
plural int out;
void main() {
  int i = 0, s = 0, j;
again:
  s += i;
  if (++i < 10) goto again;
  goto skip;
  s = -1;
skip:
  for (i = 0; i < 5; i++)
    for (j = 0; j < 5; j++)
      if (i * j == 6) goto done;
done:
  goto inside;
  { s += 1000; inside: s += 1; }
  goto hidden;
  if (0) { hidden: s += 2; goto on; }
on:
  out = 0;
  if (iproc < 5) { int n = 0; top: out += iproc; if (++n < 3) goto top; }
  samples[0] = twice(counter) + s;
  printf("%d %g\n", s, samples[0]);
}
