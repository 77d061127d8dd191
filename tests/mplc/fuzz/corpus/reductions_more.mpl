// reduceMul, reduceXor and the scans of every operator, on a part of the PEs and on none.
void main() {
  plural int x = iproc * 2654435761u, odd = x | 1;
  plural float f = 1.0f + (iproc % 7) / 64.0f;
  int m = 0, e = 0;
  float fm = 0;
  plural int s0, s1, s2, s3;
  if (iproc % 3) {
    m = reduceMul(odd) ^ reduceXor(x);
    fm = reduceMul(f);
    s0 = scanOr(x); s1 = scanAnd(x); s2 = scanXor(x, iproc % 5 == 0); s3 = scanMul(odd);
    f = scanMul(f);
  }
  if (iproc < 0) e = reduceMul(x) + reduceXor(x);
  printf("%d %g %d %d\n", m, fm, e, reduceAdd(s0 + s1 + s2 + s3));
}
