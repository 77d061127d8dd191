// A singular switch: a compare chain on the ACU; fall-through, break, default in the middle,
// continue through it, a 64-bit value, a constant value, statements before the first label.
int pick(int i) {
  int t = 0;
  switch (i) {
    t = 99;
    case 0: t += 1;
    case 1: t += 10; break;
    default: t += 100;
    case 5: case 6: t += 1000; break;
    case -1: return -7;
  }
  return t;
}
void main() {
  int i, sum = 0;
  long long big = 5000000000LL;
  for (i = -2; i < 9; i++) {
    switch (i & 3) { case 3: continue; }
    sum += pick(i);
  }
  switch (big) { case 5000000000LL: sum++; break; case 705032704: sum--; }
  switch (2) { case 1: sum = 0; case 2: sum += 3; }
  printf("%d\n", sum);
}
